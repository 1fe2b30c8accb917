// The aerial manipulator in MuJoCo as the controller sees it: its parameters read out of the
// model, truth and sensors read out of a WorldState into controller types, and Commands written
// to the actuators. The one copy, used by the episode runner and the controller's sim tests.
#pragma once

#include "controller/arm_kinematics.h"
#include "controller/command.h"
#include "controller/observation.h"
#include "controller/rigid_state.h"
#include "controller/vehicle_params.h"
#include "sim/vehicle.h"
#include "sim/world_model.h"
#include "sim/world_state.h"

namespace ffd::eval {

// Mass properties, rotors, arm and camera from the MJCF, with the arm in its home pose and the
// gripper open (controller/vehicle_params.h's defaults are checked against this in a test).
controller::VehicleParams VehicleParamsFromSim(const sim::WorldModel& model,
                                               const sim::Vehicle& vehicle);

// Body origin pose and velocity from the free joint (truth: for the odometry model and judging).
controller::RigidState ReadTruth(const sim::Vehicle& vehicle, const sim::WorldState& state);
controller::ImuSample ReadImu(const sim::Vehicle& vehicle, const sim::WorldState& state);
controller::ArmAngles ReadArm(const sim::Vehicle& vehicle, const sim::WorldState& state);
controller::GripperSensors ReadGripper(const sim::Vehicle& vehicle, const sim::WorldState& state);

// Writes rotor thrusts, arm servo set points and the gripper set point to ctrl: the only way the
// vehicle moves.
void ApplyCommand(const sim::Vehicle& vehicle, const controller::Command& command,
                  sim::WorldState* state);

// Arm at home with its servos holding it, every rotor at hover thrust with the motor lag settled
// (the start of an episode; the pose itself is set before).
void SetHoverStart(const sim::Vehicle& vehicle, const controller::VehicleParams& params,
                   sim::WorldState* state);

}  // namespace ffd::eval
