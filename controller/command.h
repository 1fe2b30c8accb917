// What the controller sends to the vehicle each tick.
#pragma once

#include <array>

namespace ffd::controller {

struct Command {
  std::array<double, 4> rotor_thrust{};  // N, fl, fr, bl, br; within the vehicle's thrust limits
  std::array<double, 3> arm_targets{};   // rad, servo set points, shoulder, elbow, wrist
  double gripper = 0;                    // m, finger travel set point (0 open, 0.048 closed)
};

}  // namespace ffd::controller
