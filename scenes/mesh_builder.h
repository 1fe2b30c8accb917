// Builds one static mesh out of many small closed pieces (leaves, twigs, flowers, trellis strings),
// so a canopy of hundreds of leaves costs one draw call and one geom (MEASURED.md: llvmpipe cost
// grows with draw calls). Every piece is a closed solid with outward-facing triangles, as MuJoCo's
// mesh compiler needs for volume and inertia.
#pragma once

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace ffd::scenes {

class MeshBuilder {
 public:
  // A flat triangular leaf: tip at center + length/2 * axis, base across `width`, `thickness`
  // thick along `normal` (a flattened tetrahedron: 4 vertices, 4 triangles).
  void AddLeaf(const Eigen::Vector3d& center, const Eigen::Vector3d& axis,
               const Eigen::Vector3d& normal, double length, double width, double thickness);
  // A box with half extents `half` along the columns of `axes` (orthonormal).
  void AddBox(const Eigen::Vector3d& center, const Eigen::Matrix3d& axes,
              const Eigen::Vector3d& half);
  // A thin rod (square cross-section `width`) from a to b.
  void AddRod(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double width);
  // A flat disc (regular `sides`-gon bipyramid) of `radius`, `thickness` along `normal`.
  void AddDisc(const Eigen::Vector3d& center, const Eigen::Vector3d& normal, double radius,
               double thickness, int sides = 5);

  bool empty() const { return faces_.empty(); }
  int triangles() const { return static_cast<int>(faces_.size() / 3); }
  int vertices() const { return static_cast<int>(vertices_.size() / 3); }
  // MJCF <mesh vertex="..." face="..."/> attribute values (fixed-point text, deterministic).
  std::string VertexText() const;
  std::string FaceText() const;

 private:
  // Adds a closed piece: vertices and triangles (indices local to the piece); flips any triangle
  // whose normal points towards the piece's centroid.
  void AddPiece(const std::vector<Eigen::Vector3d>& v, const std::vector<std::array<int, 3>>& f);
  std::vector<double> vertices_;  // 3 per vertex, m
  std::vector<int> faces_;        // 3 per triangle
};

// Any unit vector perpendicular to `n`.
Eigen::Vector3d Perpendicular(const Eigen::Vector3d& n);

}  // namespace ffd::scenes
