// Kinematics of the 3-joint pitch arm in its vertical plane (the body x-z plane through the
// shoulder): forward kinematics of the grasp centre, inverse kinematics with joint limits and a
// typed status, gravity torques for servo sag compensation, and the pre-grasp / grasp / retract
// poses of a pick.
#pragma once

#include <Eigen/Core>

#include <array>

#include "controller/vehicle_params.h"

namespace ffd::controller {

using ArmAngles = std::array<double, kNumArmJoints>;  // rad, shoulder, elbow, wrist

// A grasp-centre pose in the arm plane, body frame.
struct ArmPose {
  double x = 0, z = 0;  // m, grasp centre in the body frame (y = 0, the arm plane)
  double pitch = 0;     // rad, gripper direction below the body x axis (positive = down)
};

enum class IkStatus {
  kSolved,
  kOutOfReach,    // the wrist point is farther than the links reach (or closer than they fold)
  kJointLimits,   // reachable in the plane, but every solution breaks a joint limit
  kInvalidInput,  // NaN or infinite target
};
const char* IkStatusName(IkStatus status);

struct IkResult {
  IkStatus status = IkStatus::kInvalidInput;
  ArmAngles angles{};  // rad; meaningful only when solved
  bool ok() const { return status == IkStatus::kSolved; }
};

class ArmKinematics {
 public:
  explicit ArmKinematics(const VehicleParams& params) : params_(params) {}

  // The grasp centre pose for the given joint angles.
  ArmPose Forward(const ArmAngles& q) const;
  // Joint angles putting the grasp centre at `target`, respecting joint limits. Of the two elbow
  // solutions the one nearer `seed` (e.g. the current angles) wins.
  IkResult Inverse(const ArmPose& target, const ArmAngles& seed) const;
  // As Inverse, but when the exact pitch is infeasible tries pitches within `pitch_tolerance` (rad)
  // of the requested one, nearest first.
  IkResult InverseWithPitchFreedom(const ArmPose& target, double pitch_tolerance,
                                   const ArmAngles& seed) const;

  // N m, joint torques the servos must hold against gravity (and `payload_mass` kg at the grasp
  // centre), with the body level. Positive = along the joint's positive direction.
  ArmAngles GravityTorques(const ArmAngles& q, double payload_mass) const;
  // Servo set points that land the joints on `q` despite the servos' stiffness under gravity:
  // q - tau_gravity / stiffness (a position servo settles where its torque balances the load).
  ArmAngles SagCompensated(const ArmAngles& q, double payload_mass) const;

  bool WithinLimits(const ArmAngles& q) const;
  const VehicleParams& params() const { return params_; }

 private:
  VehicleParams params_;
};

// Poses of one pick, all with the gripper pointing along `approach` (a unit vector in the arm
// plane, body frame, (x, z)) at a fruit centred at `fruit` (body frame, (x, z)).
struct GraspPoses {
  ArmPose pre_grasp;  // `standoff` short of the fruit along the approach
  ArmPose grasp;      // grasp centre `grasp_short` short of the fruit centre along the approach
  ArmPose retract;    // pulled back along the approach and lifted
};
GraspPoses PlanGraspPoses(const Eigen::Vector2d& fruit, double approach_pitch, double standoff,
                          double retract_distance, double grasp_short = 0);

}  // namespace ffd::controller
