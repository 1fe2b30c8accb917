// The vehicle as the controller knows it: mass properties, rotors, arm and camera. Defaults are the
// nominal values of assets/vehicle/aerial_manipulator.xml; eval/ (and the controller's sim tests,
// through eval/runner/vehicle_io.h) fill it from the MJCF, and a test checks the two agree.
#pragma once

#include <Eigen/Geometry>

#include <array>

namespace ffd::controller {

inline constexpr int kNumRotors = 4;
inline constexpr int kNumArmJoints = 3;

struct RotorParams {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, thrust point in the body frame
  double spin = 1;  // +1: reaction torque along +z (clockwise seen from above), -1: along -z
};

// One arm link: the rigid part from joint i's axis to joint i+1's axis (or, for the wrist, to the
// grasp centre). Link frame: x along the link, z its "up"; the joint turns about the body y axis,
// positive angle turning the link's +x downward.
struct ArmLinkParams {
  double length = 0;                              // m, along link x
  double mass = 0;                                // kg, of this link alone (not its children)
  Eigen::Vector2d com = Eigen::Vector2d::Zero();  // m, (x, z) of that mass in the link frame
  double joint_min = 0, joint_max = 0;            // rad, joint limits
  double servo_stiffness = 0;                     // N m / rad, position servo gain
  double servo_torque_limit = 0;                  // N m
};

struct VehicleParams {
  double gravity = 9.81;  // m/s^2
  double mass = 2.308;    // kg, whole vehicle with arm and gripper
  // kg m^2, about the centre of mass in the home arm pose, body axes.
  Eigen::Matrix3d inertia = (Eigen::Matrix3d() << 0.027836, 0, 0.013040,  //
                             0, 0.098196, 0,                              //
                             0.013040, 0, 0.102236)
                                .finished();

  // fl, fr, bl, br.
  std::array<RotorParams, kNumRotors> rotors = {{{{0.18, 0.18, 0.047}, 1},
                                                 {{0.18, -0.18, 0.047}, -1},
                                                 {{-0.18, 0.18, 0.047}, -1},
                                                 {{-0.18, -0.18, 0.047}, 1}}};
  double yaw_moment_per_thrust = 0.016;    // m, reaction torque (N m) per N of thrust
  double min_thrust = 0, max_thrust = 14;  // N, per rotor
  double motor_time_constant = 0.03;       // s, first-order lag from command to thrust

  // Everything that does not move with the arm: its mass and centre of mass in the body frame.
  double base_mass = 1.968;                                              // kg
  Eigen::Vector3d base_com = Eigen::Vector3d(-0.059418, 0, -0.012604);   // m, body frame
  Eigen::Vector3d shoulder_position = Eigen::Vector3d(0.02, 0, -0.055);  // m, body frame
  // shoulder (upper arm), elbow (forearm), wrist (hand with fingers; length to the grasp centre).
  std::array<ArmLinkParams, kNumArmJoints> arm = {{
      {0.30, 0.09, {0.15, 0.0}, -0.6, 1.9, 200, 6},
      {0.26, 0.13, {0.07, 0.0}, -2.2, 2.2, 150, 4},
      {0.085, 0.12, {0.033167, 0.0}, -1.6, 1.6, 60, 2},
  }};
  std::array<double, kNumArmJoints> home_arm = {0.6, -1.2, 0.6};  // rad
  double gripper_closed_travel = 0.048;  // m, finger travel when fully closed
  double gripper_open_width = 0.100;     // m, between the pads when open

  // Onboard camera (OpenCV axes) to body.
  Eigen::Isometry3d T_body_camera = DefaultCameraPose();

  static Eigen::Isometry3d DefaultCameraPose() {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    const double s = 0.3420, c = 0.9397;  // camera pitched 20 deg down
    T.linear() << 0, -s, c,               //
        -1, 0, 0,                         //
        0, -c, -s;
    T.translation() = Eigen::Vector3d(0.126, 0, 0.012);
    return T;
  }
};

}  // namespace ffd::controller
