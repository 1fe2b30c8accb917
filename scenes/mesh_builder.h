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
  // A leaf blade: a flat diamond (tip at center + length/2 * axis, widest at 40 % from the base)
  // with a low ridge `thickness` high along `normal` (5 vertices, 6 triangles). Every vertex gets
  // `normal` as its shading normal (both faces shade like the sunlit top, as thin leaves do) and
  // texture coordinates in atlas cell (cell_u, cell_v) of a `cells` x `cells` leaf atlas
  // (LeafAtlasTexture), the leaf's axis along the cell's u.
  void AddLeafBlade(const Eigen::Vector3d& center, const Eigen::Vector3d& axis,
                    const Eigen::Vector3d& normal, double length, double width, double thickness,
                    int cell_u, int cell_v, int cells);
  // A low-poly ellipsoid (`slices` around, `stacks` pole to pole) with radial shading normals and
  // texture coordinates covering [0, uv_scale]^2, continuous around (a distant crown).
  void AddEllipsoid(const Eigen::Vector3d& center, const Eigen::Vector3d& radii, int slices,
                    int stacks, double uv_scale);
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
  // Per-vertex shading normals and texture coordinates ("" when the pieces have none).
  std::string NormalText() const;
  std::string TexcoordText() const;

 private:
  // Adds a closed piece: vertices and triangles (indices local to the piece); flips any triangle
  // whose normal points towards the piece's centroid.
  // `normals` and `uv` (per vertex, or empty) must be given for every piece of a mesh or none.
  void AddPiece(const std::vector<Eigen::Vector3d>& v, const std::vector<std::array<int, 3>>& f,
                const std::vector<Eigen::Vector3d>& normals = {},
                const std::vector<std::array<double, 2>>& uv = {});
  std::vector<double> vertices_;   // 3 per vertex, m
  std::vector<int> faces_;         // 3 per triangle
  std::vector<double> normals_;    // 3 per vertex, unit, or none
  std::vector<double> texcoords_;  // 2 per vertex, or none
};

// Any unit vector perpendicular to `n`.
Eigen::Vector3d Perpendicular(const Eigen::Vector3d& n);

}  // namespace ffd::scenes
