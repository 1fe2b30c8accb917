// The binding between the aerial manipulator's MJCF (assets/vehicle/aerial_manipulator.xml) and
// code: ids of its actuators, sensors, camera and sites, found by name once per model. Names are
// the single source of truth; a model without them fails here with the missing name.
#pragma once

#include <array>
#include <vector>

#include "sim/world_model.h"
#include "sim/world_state.h"

namespace ffd::sim {

struct Vehicle {
  static constexpr int kNumRotors = 4;
  static constexpr int kNumArmJoints = 3;

  // Looks every part up in `model`; throws ModelError naming the first one missing.
  static Vehicle Find(const WorldModel& model);

  int root_body = -1;  // the "vehicle" body (free joint)
  int root_qpos = -1;  // qpos address of the free joint (x y z qw qx qy qz)
  int root_dof = -1;   // qvel address of the free joint (vx vy vz wx wy wz, world linear)
  std::array<int, kNumRotors> rotor_actuators{};   // fl, fr, bl, br; ctrl = thrust in N
  std::array<int, kNumArmJoints> arm_actuators{};  // shoulder, elbow, wrist; ctrl = angle in rad
  std::array<int, kNumArmJoints> arm_joints{};
  int gripper_actuator = -1;                      // ctrl = finger travel in m (0 open)
  int gyro_adr = -1, accel_adr = -1;              // sensordata addresses (3 values each)
  int touch_left_adr = -1, touch_right_adr = -1;  // sensordata addresses (1 value each, N)
  int onboard_camera = -1;
  int grasp_site = -1;
  std::array<double, kNumArmJoints> home_arm{};  // rad, from the MJCF's vehicle_home_arm
  double mass = 0;                               // kg, the whole vehicle with arm and gripper
  double max_rotor_thrust = 0;                   // N, upper end of each rotor's ctrlrange

  // Puts the arm in its home pose and commands the servos to hold it; the gripper open.
  void SetHomePose(WorldState* state) const;
  // Commands (and pre-charges the motor lag with) equal thrust per rotor, in N.
  void SetRotorThrust(WorldState* state, double thrust_per_rotor, bool settle_motor_lag) const;
};

}  // namespace ffd::sim
