#include "controller/static_obstacle.h"

namespace ffd::controller {
namespace {

StaticObstacle Segment(StaticObstacle::Shape shape, const Eigen::Vector3d& a,
                       const Eigen::Vector3d& b, double radius, int id) {
  StaticObstacle o;
  o.shape = shape;
  o.id = id;
  o.pose.translation() = 0.5 * (a + b);
  o.pose.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), b - a).toRotationMatrix();
  o.size = {radius, 0.5 * (b - a).norm(), 0};
  return o;
}

}  // namespace

StaticObstacle StaticObstacle::Box(const Eigen::Vector3d& centre,
                                   const Eigen::Vector3d& half_extents, int id) {
  StaticObstacle o;
  o.shape = Shape::kBox;
  o.pose.translation() = centre;
  o.size = half_extents;
  o.id = id;
  return o;
}

StaticObstacle StaticObstacle::Sphere(const Eigen::Vector3d& centre, double radius, int id) {
  StaticObstacle o;
  o.shape = Shape::kSphere;
  o.pose.translation() = centre;
  o.size = {radius, 0, 0};
  o.id = id;
  return o;
}

StaticObstacle StaticObstacle::Ellipsoid(const Eigen::Vector3d& centre,
                                         const Eigen::Vector3d& semi_axes, int id) {
  StaticObstacle o;
  o.shape = Shape::kEllipsoid;
  o.pose.translation() = centre;
  o.size = semi_axes;
  o.id = id;
  return o;
}

StaticObstacle StaticObstacle::Capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       double radius, int id) {
  return Segment(Shape::kCapsule, a, b, radius, id);
}

StaticObstacle StaticObstacle::Cylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                        double radius, int id) {
  return Segment(Shape::kCylinder, a, b, radius, id);
}

}  // namespace ffd::controller
