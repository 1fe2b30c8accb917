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

StaticObstacle Centred(StaticObstacle::Shape shape, const Eigen::Vector3d& centre,
                       const Eigen::Vector3d& size, int id) {
  StaticObstacle o;
  o.shape = shape;
  o.pose.translation() = centre;
  o.size = size;
  o.id = id;
  return o;
}

}  // namespace

StaticObstacle StaticObstacle::Box(const Eigen::Vector3d& centre,
                                   const Eigen::Vector3d& half_extents, int id) {
  return Centred(Shape::kBox, centre, half_extents, id);
}

StaticObstacle StaticObstacle::Sphere(const Eigen::Vector3d& centre, double radius, int id) {
  return Centred(Shape::kSphere, centre, {radius, 0, 0}, id);
}

StaticObstacle StaticObstacle::Ellipsoid(const Eigen::Vector3d& centre,
                                         const Eigen::Vector3d& semi_axes, int id) {
  return Centred(Shape::kEllipsoid, centre, semi_axes, id);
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
