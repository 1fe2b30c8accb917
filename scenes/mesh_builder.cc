#include "scenes/mesh_builder.h"

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <stdexcept>

#include "scenes/mjcf_writer.h"

namespace ffd::scenes {

Eigen::Vector3d Perpendicular(const Eigen::Vector3d& n) {
  const Eigen::Vector3d other =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return n.cross(other).normalized();
}

void MeshBuilder::AddPiece(const std::vector<Eigen::Vector3d>& v,
                           const std::vector<std::array<int, 3>>& f,
                           const std::vector<Eigen::Vector3d>& normals,
                           const std::vector<std::array<double, 2>>& uv) {
  const bool had_normals = !normals_.empty(), had_uv = !texcoords_.empty();
  if (vertices() > 0 && (had_normals != !normals.empty() || had_uv != !uv.empty()))
    throw std::logic_error("MeshBuilder: pieces with and without normals or texcoords mixed");
  for (const auto& n : normals) {
    normals_.push_back(n.x());
    normals_.push_back(n.y());
    normals_.push_back(n.z());
  }
  for (const auto& t : uv) {
    texcoords_.push_back(t[0]);
    texcoords_.push_back(t[1]);
  }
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

void MeshBuilder::AddLeafBlade(const Eigen::Vector3d& center, const Eigen::Vector3d& axis,
                               const Eigen::Vector3d& normal, double length, double width,
                               double thickness, int cell_u, int cell_v, int cells) {
  const Eigen::Vector3d a = axis.normalized();
  const Eigen::Vector3d n = (normal - normal.dot(a) * a).normalized();
  const Eigen::Vector3d side = a.cross(n);
  const Eigen::Vector3d widest = center - 0.1 * length * a;
  const std::vector<Eigen::Vector3d> v = {center + 0.5 * length * a, widest + 0.5 * width * side,
                                          center - 0.5 * length * a, widest - 0.5 * width * side,
                                          widest + thickness * n};
  // Atlas cell, inset by an eighth so mipmaps do not bleed in the neighbours.
  const double du = 1.0 / cells, u0 = (cell_u + 0.125) * du, u1 = (cell_u + 0.875) * du;
  const double v0 = (cell_v + 0.125) * du, v1 = (cell_v + 0.875) * du, vm = 0.5 * (v0 + v1);
  const double uw = u0 + 0.4 * (u1 - u0);
  AddPiece(v, {{{0, 1, 2}}, {{0, 2, 3}}, {{0, 1, 4}}, {{1, 2, 4}}, {{2, 3, 4}}, {{3, 0, 4}}},
           std::vector<Eigen::Vector3d>(5, n), {{u1, vm}, {uw, v0}, {u0, vm}, {uw, v1}, {uw, vm}});
}

void MeshBuilder::AddEllipsoid(const Eigen::Vector3d& center, const Eigen::Vector3d& radii,
                               int slices, int stacks, double uv_scale) {
  std::vector<Eigen::Vector3d> v, normals;
  std::vector<std::array<double, 2>> uv;
  auto add = [&](double theta, double phi, double u) {
    const Eigen::Vector3d unit(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                               std::cos(theta));
    v.push_back(center + radii.cwiseProduct(unit));
    normals.push_back(unit.cwiseQuotient(radii).normalized());
    uv.push_back({u * uv_scale, theta / M_PI * uv_scale});
  };
  add(0, 0, 0.5);  // top pole
  for (int i = 1; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j)
      add(M_PI * i / stacks, 2 * M_PI * j / slices, std::abs(2.0 * j / slices - 1));
  }
  add(M_PI, 0, 0.5);  // bottom pole
  const int bottom = static_cast<int>(v.size()) - 1;
  auto ring = [&](int i, int j) { return 1 + (i - 1) * slices + (j % slices); };
  std::vector<std::array<int, 3>> f;
  for (int j = 0; j < slices; ++j) {
    f.push_back({0, ring(1, j), ring(1, j + 1)});
    f.push_back({bottom, ring(stacks - 1, j), ring(stacks - 1, j + 1)});
    for (int i = 1; i + 1 < stacks; ++i) {
      f.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      f.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  }
  AddPiece(v, f, normals, uv);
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

namespace {
std::string Join(const std::vector<double>& values) {
  std::string out;
  out.reserve(values.size() * 8);
  for (size_t i = 0; i < values.size(); ++i) {
    if (i) out += ' ';
    out += Num(values[i]);
  }
  return out;
}
}  // namespace

std::string MeshBuilder::VertexText() const { return Join(vertices_); }
std::string MeshBuilder::NormalText() const { return Join(normals_); }
std::string MeshBuilder::TexcoordText() const { return Join(texcoords_); }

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
