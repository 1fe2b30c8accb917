// Everything the controller is given each tick: what a real vehicle's sensors deliver, never
// simulator truth (ARCHITECTURE.md). eval/ fills it from sim/ through the odometry error model.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <vector>

#include "controller/detection.h"
#include "controller/rigid_state.h"

namespace ffd::controller {

struct ImuSample {
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   // rad/s, body axes
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  // m/s^2, specific force, body axes
};

// A non-owning view of the onboard RGB-D frame. Camera axes are OpenCV's (x right, y down,
// z forward); depth is metres along the optical axis, 0 where nothing was hit.
struct CameraView {
  double time = -1;                    // s, capture time; < 0 when no new frame arrived this tick
  int width = 0, height = 0;           // px
  const float* depth = nullptr;        // H x W, row-major, row 0 at the top
  const unsigned char* rgb = nullptr;  // H x W x 3, may be null
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();                  // px, pinhole intrinsics
  Eigen::Isometry3d T_body_camera = Eigen::Isometry3d::Identity();  // camera to body
  bool valid() const { return time >= 0 && depth != nullptr && width > 0 && height > 0; }
};

struct GripperSensors {
  double touch_left = 0, touch_right = 0;  // N, normal force on each finger pad
  double finger_travel = 0;                // m, 0 open to 0.048 closed
};

struct Observation {
  double time = 0;  // s
  ImuSample imu;
  RigidState odometry;                 // the onboard estimate (with its errors), not truth
  std::array<double, 3> arm_angles{};  // rad, shoulder, elbow, wrist (servo encoders)
  GripperSensors gripper;
  CameraView camera;
  std::vector<Detection> detections;  // from `camera`'s frame; empty when no frame this tick
};

}  // namespace ffd::controller
