// What the vehicle believes of its own camera, against the truth: intrinsics and the camera's
// mount on the body as a calibration left them. Drawn once per episode from its seed, as a real
// vehicle flies with one calibration. The renderer keeps the true camera; the controller gets
// the believed intrinsics and mount, so every box it places carries the calibration's error.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>

namespace ffd::eval {

// Defaults: a factory-calibrated RealSense and a hand-eye calibration of its mount. Sources:
//   [DYN] Intel RealSense D400 Series Dynamic Calibration Programmer's Guide (2019): factory
//         intrinsics hold focal lengths to a few tenths of a percent and principal points to
//         about a pixel at full resolution;
//   [HE]  hand-eye calibration of small UAV cameras (Kalibr camera-IMU results): rotation to
//         about 0.2-0.5 deg and translation to a few mm.
struct CalibrationErrorParams {
  bool ideal = false;                 // true: the controller knows the true camera
  double focal_rel_sigma = 0.003;     // relative, fx and fy together [DYN]
  double principal_px_sigma = 0.5;    // px at our resolution, per axis [DYN]
  double mount_angle_sigma = 0.005;   // rad per axis (0.3 deg) [HE]
  double mount_offset_sigma = 0.002;  // m per axis [HE]
};

struct CameraBelief {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();                  // px
  Eigen::Isometry3d T_body_camera = Eigen::Isometry3d::Identity();  // camera to body
};

// The believed camera for the true `K` and `T_body_camera`, drawn from `seed`. Throws
// std::invalid_argument for a negative or non-finite sigma.
CameraBelief DrawCameraBelief(const CalibrationErrorParams& params, const Eigen::Matrix3d& K,
                              const Eigen::Isometry3d& T_body_camera, std::uint64_t seed);

}  // namespace ffd::eval
