#include "controller/centre_of_mass.h"

#include <array>
#include <cmath>

namespace ffd::controller {
namespace {

// The point masses that move with the arm: links' centres of mass, then the grasp centre.
struct PointMasses {
  std::array<double, kNumArmJoints + 1> mass{};
  std::array<Eigen::Vector3d, kNumArmJoints + 1> position;  // m, body frame
};

PointMasses ArmPoints(const VehicleParams& params, const ArmAngles& q, double payload_mass) {
  PointMasses pm;
  Eigen::Vector2d joint(params.shoulder_position.x(), params.shoulder_position.z());
  double a = 0;
  for (int i = 0; i < kNumArmJoints; ++i) {
    a += q[i];
    const Eigen::Vector2d x(std::cos(a), -std::sin(a)), z(std::sin(a), std::cos(a));
    const ArmLinkParams& link = params.arm[i];
    const Eigen::Vector2d c = joint + link.com.x() * x + link.com.y() * z;
    pm.mass[i] = link.mass;
    pm.position[i] = {c.x(), params.shoulder_position.y(), c.y()};
    joint += link.length * x;
  }
  pm.mass[kNumArmJoints] = payload_mass;
  pm.position[kNumArmJoints] = {joint.x(), params.shoulder_position.y(), joint.y()};
  return pm;
}

// Parallel-axis term of a point mass at offset d.
Eigen::Matrix3d PointInertia(double m, const Eigen::Vector3d& d) {
  return m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
}

Eigen::Vector3d Com(const VehicleParams& params, const PointMasses& pm, double* total) {
  Eigen::Vector3d moment = params.base_mass * params.base_com;  // kg m
  double mass = params.base_mass;
  for (size_t i = 0; i < pm.mass.size(); ++i) {
    moment += pm.mass[i] * pm.position[i];
    mass += pm.mass[i];
  }
  *total = mass;
  return moment / mass;
}

}  // namespace

MassState VehicleMassState(const VehicleParams& params, const ArmAngles& q, double payload_mass) {
  // The base's own inertia: the home-pose inertia less the point-mass terms at home.
  const PointMasses home = ArmPoints(params, params.home_arm, 0);
  double home_mass = 0;
  const Eigen::Vector3d home_com = Com(params, home, &home_mass);
  Eigen::Matrix3d base_own =
      params.inertia - PointInertia(params.base_mass, params.base_com - home_com);
  for (int i = 0; i < kNumArmJoints; ++i) {
    base_own -= PointInertia(home.mass[i], home.position[i] - home_com);
  }

  const PointMasses now = ArmPoints(params, q, payload_mass);
  MassState out;
  out.com = Com(params, now, &out.mass);
  out.inertia = base_own + PointInertia(params.base_mass, params.base_com - out.com);
  for (size_t i = 0; i < now.mass.size(); ++i) {
    out.inertia += PointInertia(now.mass[i], now.position[i] - out.com);
  }
  return out;
}

}  // namespace ffd::controller
