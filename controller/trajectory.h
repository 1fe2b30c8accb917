// Smooth set points between waypoints: a minimum-jerk segment (zero velocity and acceleration at
// both ends) in position and yaw, its duration chosen from speed and acceleration limits.
#pragma once

#include <Eigen/Core>

namespace ffd::controller {

// What the flight controller tracks at one instant.
struct FlatSetpoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // m, body origin, world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // m/s
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // m/s^2, feedforward
  double yaw = 0;                                          // rad
  double yaw_rate = 0;                                     // rad/s
};

struct TrajectoryLimits {
  double max_speed = 1.0;         // m/s
  double max_acceleration = 1.5;  // m/s^2
  double max_yaw_rate = 1.0;      // rad/s
};

class MinimumJerkSegment {
 public:
  MinimumJerkSegment() = default;
  // From (p0, yaw0) at t0 to (p1, yaw1), at rest at both ends, as fast as `limits` allow.
  MinimumJerkSegment(const Eigen::Vector3d& p0, double yaw0, const Eigen::Vector3d& p1, double yaw1,
                     double t0, const TrajectoryLimits& limits);
  // As above but leaving p0 with velocity `v0` (m/s; zero acceleration), so a set point already
  // moving continues smoothly; the duration is the rest-to-rest one.
  MinimumJerkSegment(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0, double yaw0,
                     const Eigen::Vector3d& p1, double yaw1, double t0,
                     const TrajectoryLimits& limits);

  FlatSetpoint Sample(double t) const;  // held at the end points outside [t0, t0 + duration]
  double start_time() const { return t0_; }
  double duration() const { return duration_; }
  double end_time() const { return t0_ + duration_; }
  bool Done(double t) const { return t >= end_time(); }
  const Eigen::Vector3d& goal() const { return p1_; }
  double goal_yaw() const { return yaw0_ + dyaw_; }

 private:
  Eigen::Vector3d p0_ = Eigen::Vector3d::Zero(), p1_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v0_ = Eigen::Vector3d::Zero();  // m/s, initial velocity
  double yaw0_ = 0, dyaw_ = 0;                    // rad; dyaw_ the shortest way round
  double t0_ = 0, duration_ = 0;
};

}  // namespace ffd::controller
