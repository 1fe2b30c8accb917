// The pose and velocity of the vehicle's body frame, the one state every controller stage shares.
#pragma once

#include <Eigen/Geometry>

namespace ffd::controller {

// Body frame: origin at the centre plate, x forward, y left, z up. World frame z-up.
struct RigidState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               // m, body origin in world
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body to world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();               // m/s, body origin, world axes
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();       // rad/s, body axes
};

}  // namespace ffd::controller
