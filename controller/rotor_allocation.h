// Rotor allocation: a body wrench (collective thrust, torques about the centre of mass) to the four
// rotor thrusts through the inverse of the mixer matrix, with saturation handled by priority:
// roll and pitch torque first, then collective thrust, yaw torque last.
#pragma once

#include <Eigen/Core>

#include <array>

#include "controller/vehicle_params.h"

namespace ffd::controller {

// [4] collective thrust (N, along body z), torque about body x, y, z (N m), about the centre of
// mass.
using Wrench = Eigen::Vector4d;
using RotorThrusts = Eigen::Vector4d;  // [4] N, fl, fr, bl, br

// How much of the requested wrench the rotors deliver (later values are worse).
enum class AllocationStatus {
  kExact,             // the whole wrench
  kYawReduced,        // yaw torque scaled down, the rest exact
  kThrustShifted,     // yaw dropped and collective thrust moved to fit roll/pitch
  kRollPitchReduced,  // yaw dropped and roll/pitch torque scaled down too
};
const char* AllocationStatusName(AllocationStatus status);

struct AllocationResult {
  RotorThrusts thrusts = RotorThrusts::Zero();  // N, each within [min_thrust, max_thrust]
  Wrench achieved = Wrench::Zero();             // the wrench those thrusts produce
  AllocationStatus status = AllocationStatus::kExact;
};

class RotorAllocator {
 public:
  explicit RotorAllocator(const VehicleParams& params);

  // The mixer about a centre of mass at `com` (m, body frame): wrench = M * thrusts. The arm moves
  // the centre of mass, so the controller updates it every tick.
  void SetCentreOfMass(const Eigen::Vector3d& com);

  const Eigen::Matrix4d& mixer() const { return mixer_; }  // [4 x 4] wrench per rotor thrust
  Wrench Mix(const RotorThrusts& thrusts) const { return mixer_ * thrusts; }
  AllocationResult Allocate(const Wrench& wrench) const;

 private:
  bool Feasible(const RotorThrusts& f) const;

  VehicleParams params_;
  Eigen::Matrix4d mixer_;
  Eigen::Matrix4d inverse_;
};

}  // namespace ffd::controller
