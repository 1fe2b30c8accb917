// The scene's known static structure as the planner sees it (trunks, main branches, racks, bins):
// primitives with a pose, the kind of map a farm survey gives. eval/ converts scenes' SceneInfo.
// Foliage (a tree's leafy crown) is mapped too: leaves do not stop the vehicle, but flights between
// faces keep out of them, where a branch inside may lie a few centimetres off the planned line.
#pragma once

#include <Eigen/Geometry>

namespace ffd::controller {

struct StaticObstacle {
  enum class Shape { kBox, kCapsule, kCylinder, kSphere, kEllipsoid };
  Shape shape = Shape::kBox;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // shape frame to world
  // m. Box: half extents (x, y, z). Capsule: radius, half length of the segment along its z.
  // Cylinder: radius, half height along its z. Sphere: radius. Ellipsoid: semi-axes.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  int id = -1;  // the caller's id, reported back in hits
  // A leafy volume: transit flights keep out of it; approach corridors and sight lines pass in.
  bool foliage = false;

  static StaticObstacle Box(const Eigen::Vector3d& centre, const Eigen::Vector3d& half_extents,
                            int id = -1);
  static StaticObstacle Sphere(const Eigen::Vector3d& centre, double radius, int id = -1);
  static StaticObstacle Ellipsoid(const Eigen::Vector3d& centre, const Eigen::Vector3d& semi_axes,
                                  int id = -1);
  // A capsule or cylinder between two points.
  static StaticObstacle Capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius,
                                int id = -1);
  static StaticObstacle Cylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius,
                                 int id = -1);
};

}  // namespace ffd::controller
