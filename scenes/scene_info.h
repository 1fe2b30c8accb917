// What a generated scene contains, for the code that uses it: every fruit (to label and to pick),
// the known static structure (primitive shapes for a collision planner), collection bins and
// vehicle spawn poses. Names refer to the MJCF; ids come from binding to a compiled model.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace ffd::scenes {

struct FruitInfo {
  std::string body;  // MJCF body name (a free body); empty for a static (not pickable) fruit
  std::string geom;  // its one sphere geom (the segmentation id to label)
  std::string
      stem_weld;  // breakable weld holding it to its plant; empty if on the ground or static
  bool pickable = false;  // a free body that can be picked (hanging: held by stem_weld)
  std::string variant;    // "red", "yellow" or "green"
  double radius = 0;      // m
  double mass = 0;        // kg
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, world, at generation
  bool on_ground = false;                              // lying on the ground (fallen), not hanging
  int plant = -1;  // index of the tree / rack section it belongs to
};

// A static obstacle as a primitive shape in the world frame.
struct StaticShape {
  enum class Kind { kBox, kCapsule, kCylinder, kSphere, kEllipsoid, kPlane };
  std::string geom;  // MJCF geom name
  std::string role;  // "trunk", "branch", "rack", "shelf", "wall", "floor", "ceiling", "pipe",
                     // "bin", "clutter", "ground"
  Kind kind = Kind::kBox;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, centre
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  // Box: half extents; capsule / cylinder: radius, half length (along local z), 0; sphere: radius;
  // ellipsoid: semi-axes; plane: half extents x, y.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
};

struct BinInfo {
  std::string name;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();        // m, centre of the opening at the rim
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  // m, inner half sizes
};

struct SpawnPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, vehicle body origin
  double yaw = 0;                                      // rad, heading of body +x
};

// A region the vehicle inspects: the face of a tree canopy or of a rack tier, seen from an aisle.
struct WorkFace {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // m, centre of the fruit-bearing surface
  Eigen::Vector3d normal =
      Eigen::Vector3d::UnitX();  // horizontal unit vector pointing into the aisle
  double half_width = 0;         // m, along the face
  double half_height = 0;        // m
  double min_standoff = 0.5;     // m, closest safe camera distance to `center`
};

struct SceneInfo {
  std::string type;  // scene type name
  std::uint64_t seed = 0;
  std::vector<FruitInfo> fruit;
  std::vector<StaticShape> structure;
  // Leafy volumes (a tree's crown out to its outer leaves), as ellipsoids with role "canopy" and no
  // geom of their own: leaves do not collide, but a planner keeps flights between faces out of
  // them.
  std::vector<StaticShape> foliage;
  std::vector<BinInfo> bins;
  std::vector<SpawnPose> spawn;
  std::vector<WorkFace> faces;
  int fruit_geom_group = 2;  // MJCF geom group holding the fruit geoms and nothing else
};

// Output of a generator: MJCF text, the files it references (textures and the vehicle include)
// and the description above. WorldModel::FromXmlString(mjcf, name, assets) compiles it.
struct SceneBundle {
  std::string mjcf;
  std::map<std::string, std::string> assets;  // file name used in the MJCF -> bytes
  SceneInfo info;
};

}  // namespace ffd::scenes
