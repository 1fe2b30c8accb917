// What a MEMS IMU reports of the simulator's exact gyro and accelerometer readings: white noise
// (a noise density, so its per-sample spread follows the sample rate), a bias that starts at a
// per-seed offset and wanders as a random walk, and rotor vibration (a sinusoid at the rotor
// frequency on each axis, random phase). Seeded and deterministic.
//
// Per sample k at interval dt (s):
//   bias_k   = bias_{k-1} + N(0, bias_walk^2 dt)            (per axis)
//   reading  = truth + bias_k + N(0, density^2 / dt) + A sin(2 pi f t + phase)
#pragma once

#include <Eigen/Core>

#include <cstdint>

#include "scenes/rng.h"

namespace ffd::eval {

// Defaults: the Bosch BMI088 of Pixhawk-class flight controllers. Sources:
//   [BMI] Bosch BMI088 datasheet BST-BMI088-DS001 (rev. 1.9): gyro noise 0.014 deg/s/sqrt(Hz),
//         zero-rate offset +-1 deg/s; accelerometer noise 175 ug/sqrt(Hz) (+-3 g), offset +-20 mg.
//   [KAL] the bias random walks are the order that Allan-variance calibrations (Kalibr's IMU noise
//         model) report for this sensor class: 2e-5 rad/s^2/sqrt(Hz), 3e-3 m/s^3/sqrt(Hz).
//   [PX4] PX4 user guide, "Vibration isolation": accelerometer vibration well under 30 m/s^2
//         peak is acceptable; a soft-mounted controller on a small quadrotor sees a few m/s^2.
struct ImuErrorParams {
  bool ideal = false;                    // true: the simulator's readings as they are
  double gyro_noise_density = 2.44e-4;   // rad/s/sqrt(Hz) [BMI]
  double gyro_bias_sigma = 0.0087;       // rad/s, initial offset per axis (0.5 deg/s) [BMI]
  double gyro_bias_walk = 2e-5;          // rad/s^2/sqrt(Hz) [KAL]
  double accel_noise_density = 1.72e-3;  // m/s^2/sqrt(Hz) (175 ug) [BMI]
  double accel_bias_sigma = 0.098;       // m/s^2, initial offset per axis (10 mg) [BMI]
  double accel_bias_walk = 3e-3;         // m/s^3/sqrt(Hz) [KAL]
  double vibration_accel = 2.0;          // m/s^2 amplitude per axis [PX4]
  double vibration_gyro = 0.02;          // rad/s amplitude per axis
  double vibration_hz = 140;             // Hz, rotor rotation (~8400 rpm at hover)
};

struct ImuReading {
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   // rad/s, body axes
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  // m/s^2, specific force, body axes
};

class ImuErrorModel {
 public:
  ImuErrorModel(const ImuErrorParams& params, std::uint64_t seed);

  // The reading at time `t` (s, increasing between calls) given the exact one. The first call
  // takes `nominal_dt` as its interval.
  ImuReading Apply(double t, const ImuReading& truth, double nominal_dt = 0.002);

  const Eigen::Vector3d& gyro_bias() const { return gyro_bias_; }
  const Eigen::Vector3d& accel_bias() const { return accel_bias_; }

 private:
  Eigen::Vector3d Gauss3(double sigma);

  ImuErrorParams params_;
  scenes::Rng rng_;
  Eigen::Vector3d gyro_bias_, accel_bias_;
  Eigen::Vector3d phase_accel_, phase_gyro_;
  double last_t_ = -1;
};

}  // namespace ffd::eval
