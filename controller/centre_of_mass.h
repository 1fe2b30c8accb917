// The vehicle's centre of mass and mass as the arm moves and a fruit is held: the flight
// controller allocates torques about this point and carries this mass.
#pragma once

#include <Eigen/Core>

#include "controller/arm_kinematics.h"
#include "controller/vehicle_params.h"

namespace ffd::controller {

// Fill it with VehicleMassState(); the defaults are placeholders, not a vehicle.
struct MassState {
  double mass = 0;                                // kg, vehicle plus payload
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  // m, body frame
  // kg m^2, about `com`, body axes: the home-pose inertia with the arm links and the payload
  // moved as point masses (the links' own small rotational inertia is taken as constant).
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Identity();
};

// Mass, centre of mass and inertia with the arm at `q` and `payload_mass` kg at the grasp centre.
MassState VehicleMassState(const VehicleParams& params, const ArmAngles& q, double payload_mass);

}  // namespace ffd::controller
