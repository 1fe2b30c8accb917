#include "controller/arm_kinematics.h"

#include <algorithm>
#include <cmath>

namespace ffd::controller {
namespace {

// The in-plane direction (x, z) of a link at absolute pitch `a` (positive = below body x).
Eigen::Vector2d Direction(double a) { return {std::cos(a), -std::sin(a)}; }

// Wraps an angle to (-pi, pi].
double Wrap(double a) { return std::remainder(a, 2 * M_PI); }

double Distance(const ArmAngles& a, const ArmAngles& b) {
  double d = 0;
  for (int i = 0; i < kNumArmJoints; ++i) d += (a[i] - b[i]) * (a[i] - b[i]);
  return d;
}

}  // namespace

const char* IkStatusName(IkStatus status) {
  switch (status) {
    case IkStatus::kSolved:
      return "solved";
    case IkStatus::kOutOfReach:
      return "out_of_reach";
    case IkStatus::kJointLimits:
      return "joint_limits";
    case IkStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

ArmPose ArmKinematics::Forward(const ArmAngles& q) const {
  Eigen::Vector2d p(params_.shoulder_position.x(), params_.shoulder_position.z());
  double a = 0;
  for (int i = 0; i < kNumArmJoints; ++i) {
    a += q[i];
    p += params_.arm[i].length * Direction(a);
  }
  return {p.x(), p.y(), a};
}

bool ArmKinematics::WithinLimits(const ArmAngles& q) const {
  for (int i = 0; i < kNumArmJoints; ++i) {
    if (q[i] < params_.arm[i].joint_min || q[i] > params_.arm[i].joint_max) return false;
  }
  return true;
}

IkResult ArmKinematics::Inverse(const ArmPose& target, const ArmAngles& seed) const {
  IkResult result;
  if (!std::isfinite(target.x) || !std::isfinite(target.z) || !std::isfinite(target.pitch)) {
    return result;
  }
  const double l1 = params_.arm[0].length, l2 = params_.arm[1].length, l3 = params_.arm[2].length;
  // Wrist axis, then the planar two-link problem from the shoulder.
  const Eigen::Vector2d shoulder(params_.shoulder_position.x(), params_.shoulder_position.z());
  const Eigen::Vector2d w =
      Eigen::Vector2d(target.x, target.z) - l3 * Direction(target.pitch) - shoulder;
  const double r2 = w.squaredNorm();
  const double c2 = (r2 - l1 * l1 - l2 * l2) / (2 * l1 * l2);
  if (c2 > 1 + 1e-12 || c2 < -1 - 1e-12) {
    result.status = IkStatus::kOutOfReach;
    return result;
  }
  const double elbow = std::acos(std::clamp(c2, -1.0, 1.0));
  // Absolute pitch of the wrist point seen from the shoulder (positive = below).
  const double phi = std::atan2(-w.y(), w.x());
  result.status = IkStatus::kJointLimits;
  double best = INFINITY;
  for (double q2 : {elbow, -elbow}) {
    // Pitch of link 1 = phi - angle between link 1 and the shoulder-wrist line.
    const double q1 = Wrap(phi - std::atan2(l2 * std::sin(q2), l1 + l2 * std::cos(q2)));
    const ArmAngles q = {q1, q2, Wrap(target.pitch - q1 - q2)};
    if (!WithinLimits(q)) continue;
    const double d = Distance(q, seed);
    if (d < best) {
      best = d;
      result.angles = q;
      result.status = IkStatus::kSolved;
    }
  }
  return result;
}

IkResult ArmKinematics::InverseWithPitchFreedom(const ArmPose& target, double pitch_tolerance,
                                                const ArmAngles& seed) const {
  IkResult result = Inverse(target, seed);
  constexpr double kStep = 0.02;  // rad
  for (double dp = kStep; !result.ok() && dp <= pitch_tolerance + 1e-12; dp += kStep) {
    for (double sign : {1.0, -1.0}) {
      ArmPose t = target;
      t.pitch += sign * dp;
      const IkResult r = Inverse(t, seed);
      if (r.ok()) return r;
      // Out of reach dominates joint limits in the report: it says the base must move.
      if (r.status == IkStatus::kJointLimits) result.status = r.status;
    }
  }
  return result;
}

ArmAngles ArmKinematics::GravityTorques(const ArmAngles& q, double payload_mass) const {
  // Gravity -g z in the body frame (level body). A mass m at in-plane point p (x, z) exerts on a
  // joint at s the torque about +y: (p - s) x (0, 0, -m g) -> y component = m g (p.x - s.x).
  // Positive joint rotation about +y turns +x downward, the direction gravity pulls.
  const double g = params_.gravity;
  std::array<Eigen::Vector2d, kNumArmJoints + 1> joint;  // joint axes, then the grasp centre
  std::array<Eigen::Vector2d, kNumArmJoints> com;
  joint[0] = {params_.shoulder_position.x(), params_.shoulder_position.z()};
  double a = 0;
  for (int i = 0; i < kNumArmJoints; ++i) {
    a += q[i];
    const Eigen::Vector2d x = Direction(a), z(std::sin(a), std::cos(a));  // link axes in plane
    const ArmLinkParams& link = params_.arm[i];
    com[i] = joint[i] + link.com.x() * x + link.com.y() * z;
    joint[i + 1] = joint[i] + link.length * x;
  }
  ArmAngles tau{};
  for (int j = 0; j < kNumArmJoints; ++j) {
    double t = payload_mass * g * (joint[kNumArmJoints].x() - joint[j].x());
    for (int i = j; i < kNumArmJoints; ++i)
      t += params_.arm[i].mass * g * (com[i].x() - joint[j].x());
    tau[j] = t;
  }
  return tau;
}

ArmAngles ArmKinematics::SagCompensated(const ArmAngles& q, double payload_mass) const {
  const ArmAngles tau = GravityTorques(q, payload_mass);
  ArmAngles out{};
  for (int i = 0; i < kNumArmJoints; ++i) {
    // The servo's torque kp (target - q) balances the load torque -tau (gravity pulls +).
    out[i] = std::clamp(q[i] - tau[i] / params_.arm[i].servo_stiffness, params_.arm[i].joint_min,
                        params_.arm[i].joint_max);
  }
  return out;
}

GraspPoses PlanGraspPoses(const Eigen::Vector2d& fruit, double approach_pitch, double standoff,
                          double retract_distance, double grasp_short) {
  const Eigen::Vector2d dir = Direction(approach_pitch);
  GraspPoses poses;
  const Eigen::Vector2d grasp = fruit - grasp_short * dir;
  poses.grasp = {grasp.x(), grasp.y(), approach_pitch};
  const Eigen::Vector2d pre = fruit - standoff * dir;
  poses.pre_grasp = {pre.x(), pre.y(), approach_pitch};
  const Eigen::Vector2d back = fruit - retract_distance * dir + Eigen::Vector2d(0, 0.05);
  poses.retract = {back.x(), back.y(), approach_pitch};
  return poses;
}

}  // namespace ffd::controller
