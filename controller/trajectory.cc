#include "controller/trajectory.h"

#include <algorithm>
#include <cmath>

namespace ffd::controller {
namespace {

// Peak |s'| and |s''| of s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 on tau in [0, 1].
constexpr double kPeakVelocity = 1.875;
constexpr double kPeakAcceleration = 5.7735;

}  // namespace

MinimumJerkSegment::MinimumJerkSegment(const Eigen::Vector3d& p0, double yaw0,
                                       const Eigen::Vector3d& p1, double yaw1, double t0,
                                       const TrajectoryLimits& limits)
    : p0_(p0), p1_(p1), yaw0_(yaw0), dyaw_(std::remainder(yaw1 - yaw0, 2 * M_PI)), t0_(t0) {
  const double d = (p1 - p0).norm();
  duration_ = std::max({kPeakVelocity * d / limits.max_speed,
                        std::sqrt(kPeakAcceleration * d / limits.max_acceleration),
                        kPeakVelocity * std::abs(dyaw_) / limits.max_yaw_rate, 1e-3});
}

MinimumJerkSegment::MinimumJerkSegment(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                                       double yaw0, const Eigen::Vector3d& p1, double yaw1,
                                       double t0, const TrajectoryLimits& limits)
    : MinimumJerkSegment(p0, yaw0, p1, yaw1, t0, limits) {
  v0_ = v0;
}

FlatSetpoint MinimumJerkSegment::Sample(double t) const {
  const double T = duration_;
  const double tau = std::clamp((t - t0_) / T, 0.0, 1.0);
  const double tau2 = tau * tau, tau3 = tau2 * tau;
  const double s = tau3 * (10 - 15 * tau + 6 * tau2);
  const double ds = 30 * tau2 * (1 - 2 * tau + tau2) / T;
  const double dds = 60 * tau * (1 - 3 * tau + 2 * tau2) / (T * T);
  // With an initial velocity the quintic gains c1 (tau - 6 tau^3 + 8 tau^4 - 3 tau^5), c1 = v0 T:
  // slope c1 at the start, and zero displacement, velocity and acceleration at the end.
  const Eigen::Vector3d delta = p1_ - p0_, c1 = v0_ * T;
  const double g = tau - 6 * tau3 + 8 * tau3 * tau - 3 * tau3 * tau2;
  const double dg = (1 - 18 * tau2 + 32 * tau3 - 15 * tau2 * tau2) / T;
  const double ddg = (-36 * tau + 96 * tau2 - 60 * tau3) / (T * T);
  FlatSetpoint sp;
  sp.position = p0_ + s * delta + g * c1;
  sp.velocity = ds * delta + dg * c1;
  sp.acceleration = dds * delta + ddg * c1;
  sp.yaw = yaw0_ + s * dyaw_;
  sp.yaw_rate = ds * dyaw_;
  return sp;
}

}  // namespace ffd::controller
