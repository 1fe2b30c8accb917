#include "controller/centre_of_mass.h"

#include <cmath>

namespace ffd::controller {

MassState VehicleMassState(const VehicleParams& params, const ArmAngles& q, double payload_mass) {
  Eigen::Vector3d moment = params.base_mass * params.base_com;  // kg m
  double mass = params.base_mass;
  Eigen::Vector2d joint(params.shoulder_position.x(), params.shoulder_position.z());
  double a = 0;
  for (int i = 0; i < kNumArmJoints; ++i) {
    a += q[i];
    const Eigen::Vector2d x(std::cos(a), -std::sin(a)), z(std::sin(a), std::cos(a));
    const ArmLinkParams& link = params.arm[i];
    const Eigen::Vector2d c = joint + link.com.x() * x + link.com.y() * z;
    moment += link.mass * Eigen::Vector3d(c.x(), params.shoulder_position.y(), c.y());
    mass += link.mass;
    joint += link.length * x;
  }
  moment += payload_mass * Eigen::Vector3d(joint.x(), params.shoulder_position.y(), joint.y());
  mass += payload_mass;
  return {mass, moment / mass};
}

}  // namespace ffd::controller
