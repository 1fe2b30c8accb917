#include "scenes/mesh_builder.h"

#include <Eigen/Geometry>

#include <array>
#include <cmath>

#include "scenes/mjcf_writer.h"

namespace ffd::scenes {

Eigen::Vector3d Perpendicular(const Eigen::Vector3d& n) {
  const Eigen::Vector3d other =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return n.cross(other).normalized();
}

void MeshBuilder::AddPiece(const std::vector<Eigen::Vector3d>& v,
                           const std::vector<std::array<int, 3>>& f) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : v) centroid += p;
  centroid /= static_cast<double>(v.size());
  const int base = vertices();
  for (const auto& p : v) {
    vertices_.push_back(p.x());
    vertices_.push_back(p.y());
    vertices_.push_back(p.z());
  }
  for (auto tri : f) {
    const Eigen::Vector3d n = (v[tri[1]] - v[tri[0]]).cross(v[tri[2]] - v[tri[0]]);
    const Eigen::Vector3d c = (v[tri[0]] + v[tri[1]] + v[tri[2]]) / 3.0;
    if (n.dot(c - centroid) < 0) std::swap(tri[1], tri[2]);
    for (int i : tri) faces_.push_back(base + i);
  }
}

void MeshBuilder::AddLeaf(const Eigen::Vector3d& center, const Eigen::Vector3d& axis,
                          const Eigen::Vector3d& normal, double length, double width,
                          double thickness) {
  const Eigen::Vector3d a = axis.normalized();
  const Eigen::Vector3d n = (normal - normal.dot(a) * a).normalized();
  const Eigen::Vector3d side = a.cross(n);
  const std::vector<Eigen::Vector3d> v = {
      center + 0.5 * length * a, center - 0.5 * length * a + 0.5 * width * side,
      center - 0.5 * length * a - 0.5 * width * side, center - 0.1 * length * a + thickness * n};
  AddPiece(v, {{{0, 1, 2}}, {{0, 1, 3}}, {{1, 2, 3}}, {{2, 0, 3}}});
}

void MeshBuilder::AddBox(const Eigen::Vector3d& center, const Eigen::Matrix3d& axes,
                         const Eigen::Vector3d& half) {
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < 8; ++i) {
    const double sx = (i & 1) ? 1 : -1, sy = (i & 2) ? 1 : -1, sz = (i & 4) ? 1 : -1;
    v.push_back(center + axes.col(0) * sx * half.x() + axes.col(1) * sy * half.y() +
                axes.col(2) * sz * half.z());
  }
  AddPiece(v, {{{0, 1, 3}},
               {{0, 3, 2}},
               {{4, 5, 7}},
               {{4, 7, 6}},
               {{0, 1, 5}},
               {{0, 5, 4}},
               {{2, 3, 7}},
               {{2, 7, 6}},
               {{0, 2, 6}},
               {{0, 6, 4}},
               {{1, 3, 7}},
               {{1, 7, 5}}});
}

void MeshBuilder::AddRod(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double width) {
  const Eigen::Vector3d d = b - a;
  const double len = d.norm();
  if (len <= 0) return;
  Eigen::Matrix3d axes;
  axes.col(2) = d / len;
  axes.col(0) = Perpendicular(axes.col(2));
  axes.col(1) = axes.col(2).cross(axes.col(0));
  AddBox(0.5 * (a + b), axes, Eigen::Vector3d(0.5 * width, 0.5 * width, 0.5 * len));
}

void MeshBuilder::AddDisc(const Eigen::Vector3d& center, const Eigen::Vector3d& normal,
                          double radius, double thickness, int sides) {
  const Eigen::Vector3d n = normal.normalized(), u = Perpendicular(n), w = n.cross(u);
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < sides; ++i) {
    const double t = 2 * M_PI * i / sides;
    v.push_back(center + radius * (std::cos(t) * u + std::sin(t) * w));
  }
  v.push_back(center + 0.5 * thickness * n);
  v.push_back(center - 0.5 * thickness * n);
  std::vector<std::array<int, 3>> f;
  for (int i = 0; i < sides; ++i) {
    f.push_back({i, (i + 1) % sides, sides});
    f.push_back({i, (i + 1) % sides, sides + 1});
  }
  AddPiece(v, f);
}

std::string MeshBuilder::VertexText() const {
  std::string out;
  out.reserve(vertices_.size() * 8);
  for (size_t i = 0; i < vertices_.size(); ++i) {
    if (i) out += ' ';
    out += Num(vertices_[i]);
  }
  return out;
}

std::string MeshBuilder::FaceText() const {
  std::string out;
  out.reserve(faces_.size() * 5);
  for (size_t i = 0; i < faces_.size(); ++i) {
    if (i) out += ' ';
    out += std::to_string(faces_[i]);
  }
  return out;
}

}  // namespace ffd::scenes
