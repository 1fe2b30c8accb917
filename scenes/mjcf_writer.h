// Writing generated MJCF: deterministic number formatting and a SceneWriter that both generators
// use for the parts every scene shares (visual settings, materials, fruit with breakable stems,
// static shapes recorded in SceneInfo, merged meshes), so the two scene types stay consistent.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <map>
#include <sstream>
#include <string>

#include "scenes/mesh_builder.h"
#include "scenes/rng.h"
#include "scenes/scene_info.h"
#include "scenes/scene_spec.h"
#include "scenes/textures.h"

namespace ffd::scenes {

// Fixed-point text with at most 5 decimals, trailing zeros trimmed, never "-0": the same bytes on
// every platform for the same double.
std::string Num(double x);
std::string Vec(const Eigen::Vector3d& v);
std::string Rgb(const std::array<double, 3>& c);

// Contact bits (contype / conaffinity): the vehicle is 1/1 (its MJCF); static structure 4/1
// (touches the vehicle only); fruit 2/1 (vehicle, ground and bins, never each other, leaves or
// branches); ground and bins 1/1; decor (leaves, lights, far trees) 0/0.
class SceneWriter {
 public:
  SceneWriter(const SceneSpec& spec, std::uint64_t seed, SceneInfo* info);

  std::ostringstream& assets() { return assets_; }
  std::ostringstream& world() { return world_; }
  // Adds a texture file (custom format) to the bundle's assets.
  void AddTextureFile(const std::string& file_name, std::string bytes);
  // Adds a cube texture `name` of `type` ("cube" or "skybox") from six faces (one file each).
  void AddCubeTexture(const std::string& name, const std::string& type, const CubeFaces& faces);

  // A static primitive that collides with the vehicle, recorded in SceneInfo::structure.
  void AddStatic(const std::string& role, StaticShape::Kind kind, const Eigen::Vector3d& pos,
                 const Eigen::Quaterniond& quat, const Eigen::Vector3d& size,
                 const std::string& material, const std::string& geom_class = "static");
  // A capsule or cylinder from a to b, static (recorded).
  void AddStaticSegment(const std::string& role, StaticShape::Kind kind, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b, double radius, const std::string& material);
  // An open-topped collection bin standing on the ground at (x, y): a floor and four walls
  // (static, recorded), and its opening in SceneInfo::bins.
  void AddCollectionBin(double x, double y, double half_width, double height,
                        const std::string& material);
  // A merged decor mesh (no contacts) in world coordinates, with its normals and texture
  // coordinates if the pieces have them; empty builders are skipped.
  void AddDecorMesh(const std::string& name, const MeshBuilder& mesh, const std::string& material);
  // A fruit: hanging or lying on the ground. Returns its index in SceneInfo::fruit. Its MJCF is
  // written by Finish, which decides which hanging fruit are pickable.
  int AddFruit(const Eigen::Vector3d& pos, double radius, const std::string& variant, bool hanging,
               int plant);
  // Samples a fruit radius and variant from the spec.
  double SampleRadius(Rng& rng) const;
  std::string SampleVariant(Rng& rng) const;

  // A fixed camera named `name` at `pos` looking at `target` (world z up), fovy in degrees.
  void AddCamera(const std::string& name, const Eigen::Vector3d& pos, const Eigen::Vector3d& target,
                 double fovy);
  // The complete MJCF document. The `fruit.max_pickable` hanging fruit nearest `reference` become
  // free bodies held by breakable stem welds; the other hanging fruit are static geoms (still
  // labelled); fruit on the ground are free bodies resting on it.
  std::string Finish(const std::string& model_name, const Eigen::Vector3d& reference);

 private:
  std::string NextName(const std::string& role);
  const SceneSpec& spec_;
  SceneInfo* info_;
  void EmitFruit(const Eigen::Vector3d& reference);
  std::ostringstream assets_, world_, equality_, custom_;
  std::map<std::string, int> counters_;
  std::map<std::string, std::string> textures_;

 public:
  std::map<std::string, std::string> TakeTextures() { return std::move(textures_); }
};

}  // namespace ffd::scenes
