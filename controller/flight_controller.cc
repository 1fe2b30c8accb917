#include "controller/flight_controller.h"

#include <algorithm>
#include <cmath>

namespace ffd::controller {

Eigen::Matrix3d Hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(),  //
      v.z(), 0, -v.x(),   //
      -v.y(), v.x(), 0;
  return S;
}

Eigen::Vector3d Vee(const Eigen::Matrix3d& S) { return {S(2, 1), S(0, 2), S(1, 0)}; }

Eigen::Matrix3d YawRotation(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

double YawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

FlightController::FlightController(const VehicleParams& params, const FlightGains& gains)
    : params_(params), gains_(gains), allocator_(params) {}

void FlightController::Reset() {
  integral_.setZero();
  last_t_ = -1;
}

RigidState FlightController::Predict(const RigidState& odometry, const ImuSample& imu) const {
  const double L = gains_.odometry_latency;
  RigidState s = odometry;
  s.angular_velocity = imu.gyro;
  if (L <= 0) return s;
  const Eigen::Matrix3d R = odometry.orientation.toRotationMatrix();
  const Eigen::Vector3d accel = R * imu.accel - Eigen::Vector3d(0, 0, params_.gravity);
  s.position += odometry.velocity * L + 0.5 * accel * L * L;
  s.velocity += accel * L;
  const Eigen::Vector3d rotation = imu.gyro * L;  // body axes
  if (rotation.norm() > 0) {
    s.orientation = odometry.orientation *
                    Eigen::Quaterniond(Eigen::AngleAxisd(rotation.norm(), rotation.normalized()));
  }
  s.orientation.normalize();
  return s;
}

FlightOutput FlightController::Update(double t, const RigidState& odometry, const ImuSample& imu,
                                      const FlatSetpoint& setpoint, const MassState& mass) {
  const double dt = last_t_ < 0 ? 0.0 : std::clamp(t - last_t_, 0.0, 0.1);
  last_t_ = t;
  const RigidState s = Predict(odometry, imu);
  const Eigen::Matrix3d R = s.orientation.toRotationMatrix();
  const Eigen::Vector3d& w = s.angular_velocity;
  const Eigen::Vector3d e3 = Eigen::Vector3d::UnitZ();
  FlightOutput out;

  // Translational errors of the centre of mass; its set point is the body origin's, shifted by the
  // com offset as it would sit on a level vehicle at the desired yaw.
  const Eigen::Vector3d com_world = R * mass.com;
  const Eigen::Vector3d x = s.position + com_world;
  const Eigen::Vector3d v = s.velocity + R * w.cross(mass.com);
  const Eigen::Vector3d x_d = setpoint.position + YawRotation(setpoint.yaw) * mass.com;
  const Eigen::Vector3d e_x = x - x_d, e_v = v - setpoint.velocity;
  out.position_error = e_x;
  if (!integral_frozen_) integral_ += e_x * dt;
  const Eigen::Vector3d i_acc = gains_.ki.cwiseProduct(integral_);
  if (i_acc.norm() > gains_.integral_limit) {
    integral_ *= gains_.integral_limit / i_acc.norm();  // anti-windup: hold at the limit
  }

  // Desired force (world), with the tilt clipped so a large error cannot flip the vehicle.
  Eigen::Vector3d acc = -gains_.kx.cwiseProduct(e_x) - gains_.kv.cwiseProduct(e_v) -
                        gains_.ki.cwiseProduct(integral_) + setpoint.acceleration;
  acc.z() = std::max(acc.z() + params_.gravity, 0.2 * params_.gravity);  // never push down
  const double horizontal = acc.head<2>().norm(), max_h = acc.z() * std::tan(gains_.max_tilt);
  if (horizontal > max_h) acc.head<2>() *= max_h / horizontal;
  const Eigen::Vector3d force = mass.mass * acc;
  out.force = force;

  // Desired attitude: b3 along the force, b1 as close to the desired heading as b3 allows.
  const Eigen::Vector3d b3 = force.normalized();
  const Eigen::Vector3d b1c(std::cos(setpoint.yaw), std::sin(setpoint.yaw), 0);
  Eigen::Vector3d b2 = b3.cross(b1c);
  if (b2.norm() < 1e-6) b2 = R.col(1);  // heading undefined with b3 horizontal: keep ours
  b2.normalize();
  Eigen::Matrix3d R_d;
  R_d.col(0) = b2.cross(b3);
  R_d.col(1) = b2;
  R_d.col(2) = b3;
  out.R_desired = R_d;

  // Attitude and rate errors; the desired rate is the yaw rate only (the feedforward of the
  // trajectory's tilt rate is left out: the trajectories are slow next to the attitude loop).
  const Eigen::Vector3d e_R = 0.5 * Vee(R_d.transpose() * R - R.transpose() * R_d);
  const Eigen::Vector3d w_d = R.transpose() * (setpoint.yaw_rate * e3);
  const Eigen::Vector3d e_w = w - w_d;
  out.attitude_error = e_R;
  const Eigen::Matrix3d& J = mass.inertia;  // follows the arm pose and the payload
  const Eigen::Vector3d torque =
      -J * (gains_.kR.cwiseProduct(e_R) + gains_.kw.cwiseProduct(e_w)) + w.cross(J * w);

  const double thrust = force.dot(R * e3);
  out.wrench_request << thrust, torque;
  allocator_.SetCentreOfMass(mass.com);
  out.allocation = allocator_.Allocate(out.wrench_request);
  return out;
}

}  // namespace ffd::controller
