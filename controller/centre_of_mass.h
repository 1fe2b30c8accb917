// The vehicle's centre of mass and mass as the arm moves and a fruit is held: the flight
// controller allocates torques about this point and carries this mass.
#pragma once

#include <Eigen/Core>

#include "controller/arm_kinematics.h"
#include "controller/vehicle_params.h"

namespace ffd::controller {

struct MassState {
  double mass = 0;                                // kg, vehicle plus payload
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  // m, body frame
};

// Mass and centre of mass with the arm at `q` and `payload_mass` kg at the grasp centre.
MassState VehicleMassState(const VehicleParams& params, const ArmAngles& q, double payload_mass);

}  // namespace ffd::controller
