// Geometric tracking control on SE(3) (Lee, Leok, McClamroch, "Geometric tracking control of a
// quadrotor UAV on SE(3)", CDC 2010) for the aerial manipulator: position and velocity errors of
// the centre of mass give the desired thrust vector, attitude and angular-rate errors on SO(3) give
// the body torques, and the rotor allocator turns both into rotor thrusts. The centre of mass and
// mass follow the arm pose and a held fruit (centre_of_mass.h); the odometry's latency is predicted
// away with the IMU.
#pragma once

#include <Eigen/Geometry>

#include "controller/centre_of_mass.h"
#include "controller/observation.h"
#include "controller/rigid_state.h"
#include "controller/rotor_allocation.h"
#include "controller/trajectory.h"
#include "controller/vehicle_params.h"

namespace ffd::controller {

// Gains as accelerations per error, so they do not change with the carried mass or inertia:
// force = mass * (kx e_x + ...), torque = inertia * (kR e_R + ...).
struct FlightGains {
  Eigen::Vector3d kx = {9.0, 9.0, 12.0};  // 1/s^2, position
  Eigen::Vector3d kv = {5.4, 5.4, 7.0};   // 1/s, velocity
  Eigen::Vector3d ki = {2.0, 2.0, 3.0};   // 1/s^3, position integral (mass and thrust errors)
  double integral_limit = 1.5;            // m/s^2, largest integral correction
  Eigen::Vector3d kR = {150, 150, 30};    // 1/s^2, attitude
  Eigen::Vector3d kw = {20, 20, 8};       // 1/s, angular rate
  double max_tilt = 0.7;                  // rad, the desired thrust vector is clipped to this
  double odometry_latency = 0.0;          // s, how far to predict the odometry forward
};

struct FlightOutput {
  AllocationResult allocation;  // rotor thrusts and the wrench they achieve
  Wrench wrench_request = Wrench::Zero();
  Eigen::Matrix3d R_desired = Eigen::Matrix3d::Identity();   // body to world
  Eigen::Vector3d force = Eigen::Vector3d::Zero();           // N, desired force, world
  Eigen::Vector3d position_error = Eigen::Vector3d::Zero();  // m, centre of mass, world
  Eigen::Vector3d attitude_error = Eigen::Vector3d::Zero();  // rad, e_R (body axes)
};

class FlightController {
 public:
  FlightController(const VehicleParams& params, const FlightGains& gains);

  void Reset();  // clears the integral and the clock
  // Holds the position integral at its value while frozen: in contact (pulling a stem) the
  // position error is intended and must not wind the integral up.
  void FreezeIntegral(bool frozen) { integral_frozen_ = frozen; }
  // One control tick at time `t` (s): the odometry estimate, the IMU (its gyro is the rate
  // feedback, it is not delayed), the set point for the body origin and the current mass state.
  FlightOutput Update(double t, const RigidState& odometry, const ImuSample& imu,
                      const FlatSetpoint& setpoint, const MassState& mass);

  // The odometry predicted forward by the latency with the IMU: the controller's state estimate.
  RigidState Predict(const RigidState& odometry, const ImuSample& imu) const;
  const FlightGains& gains() const { return gains_; }

 private:
  VehicleParams params_;
  FlightGains gains_;
  RotorAllocator allocator_;
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();  // m s, of the position error
  double last_t_ = -1;
  bool integral_frozen_ = false;
};

// Skew-symmetric matrix of v (hat map) and its inverse (vee map).
Eigen::Matrix3d Hat(const Eigen::Vector3d& v);
Eigen::Vector3d Vee(const Eigen::Matrix3d& S);
// Rotation about world z by yaw.
Eigen::Matrix3d YawRotation(double yaw);
// Yaw of a body-to-world rotation (the heading of its x axis).
double YawOf(const Eigen::Matrix3d& R);

}  // namespace ffd::controller
