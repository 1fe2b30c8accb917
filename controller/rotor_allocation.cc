#include "controller/rotor_allocation.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ffd::controller {
namespace {

constexpr double kSlack = 1e-9;  // N, tolerance of the thrust limits checks

// The interval of scalars s with lo <= base + s * dir <= hi for every rotor; empty if lo > hi.
struct Interval {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool empty() const { return lo > hi; }
};

Interval FeasibleScale(const RotorThrusts& base, const RotorThrusts& dir, double fmin,
                       double fmax) {
  Interval s;
  for (int i = 0; i < kNumRotors; ++i) {
    if (std::abs(dir[i]) < 1e-12) {
      if (base[i] < fmin - kSlack || base[i] > fmax + kSlack) return {1, 0};
      continue;
    }
    double a = (fmin - base[i]) / dir[i], b = (fmax - base[i]) / dir[i];
    if (a > b) std::swap(a, b);
    s.lo = std::max(s.lo, a);
    s.hi = std::min(s.hi, b);
  }
  return s;
}

}  // namespace

const char* AllocationStatusName(AllocationStatus status) {
  switch (status) {
    case AllocationStatus::kExact:
      return "exact";
    case AllocationStatus::kYawReduced:
      return "yaw_reduced";
    case AllocationStatus::kThrustShifted:
      return "thrust_shifted";
    case AllocationStatus::kRollPitchReduced:
      return "roll_pitch_reduced";
  }
  return "unknown";
}

RotorAllocator::RotorAllocator(const VehicleParams& params) : params_(params) {
  SetCentreOfMass(Eigen::Vector3d::Zero());
}

void RotorAllocator::SetCentreOfMass(const Eigen::Vector3d& com) {
  // Thrust f_i along body z at r_i: torque about com is (r_i - com) x (0, 0, f_i), plus the
  // rotor's reaction torque spin_i * k * f_i about z. The com's z offset drops out.
  for (int i = 0; i < kNumRotors; ++i) {
    const Eigen::Vector3d r = params_.rotors[i].position - com;
    mixer_(0, i) = 1;
    mixer_(1, i) = r.y();
    mixer_(2, i) = -r.x();
    mixer_(3, i) = params_.rotors[i].spin * params_.yaw_moment_per_thrust;
  }
  inverse_ = mixer_.inverse();
}

bool RotorAllocator::Feasible(const RotorThrusts& f) const {
  return (f.array() >= params_.min_thrust - kSlack).all() &&
         (f.array() <= params_.max_thrust + kSlack).all();
}

AllocationResult RotorAllocator::Allocate(const Wrench& wrench) const {
  const double fmin = params_.min_thrust, fmax = params_.max_thrust;
  const RotorThrusts u_thrust = inverse_.col(0);
  const RotorThrusts u_yaw = inverse_.col(3) * wrench[3];
  const RotorThrusts u_roll_pitch = inverse_.col(1) * wrench[1] + inverse_.col(2) * wrench[2];
  AllocationResult result;
  const RotorThrusts no_yaw = wrench[0] * u_thrust + u_roll_pitch;

  if (Feasible(no_yaw + u_yaw)) {
    result.thrusts = no_yaw + u_yaw;
    result.status = AllocationStatus::kExact;
  } else if (const Interval yaw = FeasibleScale(no_yaw, u_yaw, fmin, fmax);
             Feasible(no_yaw) && !yaw.empty() && yaw.hi >= 0) {
    // Yaw torque scaled by the largest factor in [0, 1] that fits.
    result.thrusts = no_yaw + std::clamp(yaw.hi, 0.0, 1.0) * u_yaw;
    result.status = AllocationStatus::kYawReduced;
  } else if (const Interval thrust = FeasibleScale(u_roll_pitch, u_thrust, fmin, fmax);
             !thrust.empty()) {
    // The collective thrust nearest the request that leaves room for roll and pitch.
    result.thrusts = std::clamp(wrench[0], thrust.lo, thrust.hi) * u_thrust + u_roll_pitch;
    result.status = AllocationStatus::kThrustShifted;
  } else {
    // Roll and pitch torque scaled by the largest factor for which some thrust fits (bisection:
    // feasibility shrinks monotonically with the factor, and 0 always fits since thrusts >= 0).
    double lo = 0, hi = 1;
    for (int it = 0; it < 30; ++it) {
      const double mid = 0.5 * (lo + hi);
      (FeasibleScale(mid * u_roll_pitch, u_thrust, fmin, fmax).empty() ? hi : lo) = mid;
    }
    const Interval t = FeasibleScale(lo * u_roll_pitch, u_thrust, fmin, fmax);
    const double collective = t.empty() ? wrench[0] : std::clamp(wrench[0], t.lo, t.hi);
    result.thrusts = collective * u_thrust + lo * u_roll_pitch;
    result.status = AllocationStatus::kRollPitchReduced;
  }
  result.thrusts = result.thrusts.cwiseMax(fmin).cwiseMin(fmax);
  result.achieved = Mix(result.thrusts);
  return result;
}

}  // namespace ffd::controller
