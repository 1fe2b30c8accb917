// The vehicle in MuJoCo as the controller sees it, for the controller's closed-loop tests: a model,
// its state and the vehicle binding, with truth, sensors and commands through
// eval/runner/vehicle_io.h (the same code the episode runner uses).
#pragma once

#include <string>

#include "controller/arm_kinematics.h"
#include "controller/command.h"
#include "controller/observation.h"
#include "controller/rigid_state.h"
#include "controller/vehicle_params.h"
#include "sim/vehicle.h"
#include "sim/world_model.h"
#include "sim/world_state.h"

namespace ffd::controller::testing {

class SimHarness {
 public:
  // The vehicle alone, or `scene_xml` (a whole MJCF that includes "aerial_manipulator.xml").
  explicit SimHarness(const std::string& scene_xml = "");

  // Arm at home, servos holding it, rotors at hover thrust with the motor lag settled.
  void ResetToHover();

  RigidState Truth() const;  // body origin pose and velocity from the free joint
  ImuSample Imu() const;     // gyro and accelerometer sensors
  ArmAngles Arm() const;     // joint encoders
  GripperSensors Gripper() const;
  void Apply(const Command& command);  // writes ctrl; the vehicle moves only through these
  void Step() { sim::Step(model_, &state_); }
  double time() const { return state_.time(); }
  double dt() const { return model_.timestep(); }

  const sim::WorldModel& model() const { return model_; }
  const sim::Vehicle& vehicle() const { return vehicle_; }
  sim::WorldState& state() { return state_; }
  const VehicleParams& params() const { return params_; }

 private:
  sim::WorldModel model_;
  sim::Vehicle vehicle_;
  sim::WorldState state_;
  VehicleParams params_;
};

// Whole-model MJCF text for the vehicle with `body_xml` added to the world body and `extra_xml`
// after it (equality, contact, ...).
std::string VehicleScene(const std::string& body_xml, const std::string& extra_xml = "");

// Path of assets/vehicle/aerial_manipulator.xml.
std::string VehicleMjcfPath();

}  // namespace ffd::controller::testing
