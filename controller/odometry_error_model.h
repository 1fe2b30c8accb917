// The onboard odometry the controller receives, modelled as truth through documented errors: it
// stands in for the visual-inertial SLAM of the paper's vehicle. Deterministic: the same truth
// sequence and seed give the same estimates. eval/ feeds it sim truth; controller/ never sees
// truth.
//
// Error model, per sample at time t (truth sampled at 500 Hz or slower):
//   delayed  = truth at t - latency (held at the first sample before that)
//   position = delayed.position + bias + drift(t) + N(0, position_noise^2) per axis
//   drift    = random walk, drift(t + dt) = drift(t) + N(0, drift_rate^2 dt) per axis
//   velocity = delayed.velocity + N(0, velocity_noise^2) per axis
//   attitude = delayed.orientation * exp(N(0, attitude_noise^2) per axis) * yaw drift
//   angular_velocity = delayed.angular_velocity + N(0, rate_noise^2)
// `bias` is drawn once per seed, N(0, position_bias^2) per axis.
//
// Near foliage the estimate degrades (docs/sensing.md, "Odometry"): the errors above hold while at
// least `nominal_feature_share` of the camera's pixels show structure a VIO can track. With a share
// s below it, every white noise and both drift rates are scaled by
//   k = min(max_degradation, sqrt(nominal_feature_share / s)),
// since a least-squares estimate from N independent feature tracks errs as 1 / sqrt(N). The bias
// and the latency are not scaled.
#pragma once

#include <deque>
#include <random>
#include <vector>

#include "controller/rigid_state.h"

namespace ffd::controller {

// Nominal values: a good VIO at 1-2 m from texture-rich foliage (centimetre-class over a flight).
struct OdometryErrorParams {
  double latency = 0.010;         // s
  double position_noise = 0.002;  // m, white, per axis
  double position_bias = 0.005;   // m, per-seed constant offset, per axis (standard deviation)
  double drift_rate = 0.002;      // m / sqrt(s), random walk per axis
  double velocity_noise = 0.01;   // m/s, white, per axis
  double attitude_noise = 0.002;  // rad, white, per axis
  double yaw_drift_rate = 0.001;  // rad / sqrt(s), random walk
  double rate_noise = 0.005;      // rad/s, white, per axis
  // Trackable pixels are those at a depth in [feature_near, feature_far]: nearer leaves flutter in
  // the rotor downwash and sweep across the view, so their tracks fail as outliers; the sky and
  // the far distance give no usable parallax.
  bool foliage_degradation = true;
  double feature_near = 0.5;           // m
  double feature_far = 10.0;           // m
  double nominal_feature_share = 0.5;  // the share the figures above assume
  double max_degradation = 4.0;        // k's cap: past it the VIO would be lost, not degraded
  static OdometryErrorParams Perfect() {
    OdometryErrorParams p{0, 0, 0, 0, 0, 0, 0, 0};
    p.foliage_degradation = false;
    return p;
  }
};

// The share of a depth image (metres, 0 = nothing hit) inside [near, far]; 1 for an empty image.
double TrackableShare(const std::vector<float>& depth, double near, double far);

class OdometryErrorModel {
 public:
  OdometryErrorModel(const OdometryErrorParams& params, unsigned seed);

  // The estimate at time `t` (s, non-decreasing between calls) given the truth at `t`.
  RigidState Apply(double t, const RigidState& truth);

  // The trackable share of the latest camera frame (TrackableShare of its depth); it holds until
  // the next one. Ignored unless `foliage_degradation`; the share is 1 until the first frame.
  void SetFeatureShare(double share);
  // k, the factor the errors are scaled by now.
  double degradation() const { return degradation_; }

  const Eigen::Vector3d& bias() const { return bias_; }
  const Eigen::Vector3d& drift() const { return drift_; }

 private:
  struct Sample {
    double t;
    RigidState truth;
  };
  double Gauss(double sigma) { return sigma > 0 ? sigma * normal_(rng_) : 0.0; }
  Eigen::Vector3d Gauss3(double sigma) { return {Gauss(sigma), Gauss(sigma), Gauss(sigma)}; }

  OdometryErrorParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::deque<Sample> history_;
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d drift_ = Eigen::Vector3d::Zero();
  double yaw_drift_ = 0;
  double last_t_ = -1;
  double degradation_ = 1;
};

}  // namespace ffd::controller
