// Fills controller::VehicleParams from the vehicle's MJCF through sim/: the one place that reads
// the vehicle's mass properties, rotors, arm and camera out of MuJoCo. Lives with the tests until
// eval/ takes it over (eval/ is the only module that may join sim/ and controller/).
#pragma once

#include "controller/vehicle_params.h"
#include "sim/vehicle.h"
#include "sim/world_model.h"

namespace ffd::controller::testing {

// Reads the parameters with the arm in its home pose and the gripper open.
VehicleParams VehicleParamsFromSim(const sim::WorldModel& model, const sim::Vehicle& vehicle);

// Path of assets/vehicle/aerial_manipulator.xml.
std::string VehicleMjcfPath();

}  // namespace ffd::controller::testing
