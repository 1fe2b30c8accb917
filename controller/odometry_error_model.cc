#include "controller/odometry_error_model.h"

#include <algorithm>
#include <cmath>

namespace ffd::controller {

OdometryErrorModel::OdometryErrorModel(const OdometryErrorParams& params, unsigned seed)
    : params_(params), rng_(seed) {
  bias_ = Gauss3(params_.position_bias);
}

double TrackableShare(const std::vector<float>& depth, double near, double far) {
  if (depth.empty()) return 1;
  const auto inside =
      std::count_if(depth.begin(), depth.end(), [&](float z) { return z >= near && z <= far; });
  return static_cast<double>(inside) / static_cast<double>(depth.size());
}

void OdometryErrorModel::SetFeatureShare(double share) {
  if (!params_.foliage_degradation) return;
  const double nominal = params_.nominal_feature_share;
  // k = sqrt(nominal / share), written so that share 0 gives the cap rather than a division by 0.
  const double cap = std::max(1.0, params_.max_degradation);
  degradation_ = share * cap * cap <= nominal ? cap : std::max(1.0, std::sqrt(nominal / share));
}

RigidState OdometryErrorModel::Apply(double t, const RigidState& truth) {
  const double dt = last_t_ < 0 ? 0.0 : std::max(0.0, t - last_t_);
  last_t_ = t;
  const double k = degradation_;
  drift_ += Gauss3(k * params_.drift_rate * std::sqrt(dt));
  yaw_drift_ += Gauss(k * params_.yaw_drift_rate * std::sqrt(dt));

  // The newest truth no younger than the latency (the oldest one while the history is short).
  history_.push_back({t, truth});
  while (history_.size() > 1 && history_[1].t <= t - params_.latency + 1e-9) {
    history_.pop_front();
  }
  const RigidState& delayed = history_.front().truth;

  RigidState out = delayed;
  out.position += bias_ + drift_ + Gauss3(k * params_.position_noise);
  out.velocity += Gauss3(k * params_.velocity_noise);
  const Eigen::Vector3d tilt = Gauss3(k * params_.attitude_noise);
  Eigen::Quaterniond noise = Eigen::Quaterniond::Identity();
  if (tilt.norm() > 0) noise = Eigen::AngleAxisd(tilt.norm(), tilt.normalized());
  out.orientation = (Eigen::Quaterniond(Eigen::AngleAxisd(yaw_drift_, Eigen::Vector3d::UnitZ())) *
                     delayed.orientation * noise)
                        .normalized();
  out.angular_velocity += Gauss3(k * params_.rate_noise);
  return out;
}

}  // namespace ffd::controller
