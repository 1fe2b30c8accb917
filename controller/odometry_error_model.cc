#include "controller/odometry_error_model.h"

#include <cmath>

namespace ffd::controller {

OdometryErrorModel::OdometryErrorModel(const OdometryErrorParams& params, unsigned seed)
    : params_(params), rng_(seed) {
  bias_ = Gauss3(params_.position_bias);
}

RigidState OdometryErrorModel::Apply(double t, const RigidState& truth) {
  const double dt = last_t_ < 0 ? 0.0 : std::max(0.0, t - last_t_);
  last_t_ = t;
  drift_ += Gauss3(params_.drift_rate * std::sqrt(dt));
  yaw_drift_ += Gauss(params_.yaw_drift_rate * std::sqrt(dt));

  // The newest truth no younger than the latency (the oldest one while the history is short).
  history_.push_back({t, truth});
  while (history_.size() > 1 && history_[1].t <= t - params_.latency + 1e-9) {
    history_.pop_front();
  }
  const RigidState& delayed = history_.front().truth;

  RigidState out = delayed;
  out.position += bias_ + drift_ + Gauss3(params_.position_noise);
  out.velocity += Gauss3(params_.velocity_noise);
  const Eigen::Vector3d tilt = Gauss3(params_.attitude_noise);
  Eigen::Quaterniond noise = Eigen::Quaterniond::Identity();
  if (tilt.norm() > 0) noise = Eigen::AngleAxisd(tilt.norm(), tilt.normalized());
  out.orientation = (Eigen::Quaterniond(Eigen::AngleAxisd(yaw_drift_, Eigen::Vector3d::UnitZ())) *
                     delayed.orientation * noise)
                        .normalized();
  out.angular_velocity += Gauss3(params_.rate_noise);
  return out;
}

}  // namespace ffd::controller
