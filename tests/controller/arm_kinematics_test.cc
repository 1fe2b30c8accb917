#include "controller/arm_kinematics.h"

#include <gtest/gtest.h>

#include <random>

#include "controller/centre_of_mass.h"

namespace ffd::controller {
namespace {

ArmAngles RandomAnglesWithinLimits(const VehicleParams& p, std::mt19937* rng) {
  ArmAngles q{};
  for (int i = 0; i < kNumArmJoints; ++i) {
    q[i] = std::uniform_real_distribution<double>(p.arm[i].joint_min, p.arm[i].joint_max)(*rng);
  }
  return q;
}

TEST(ArmKinematicsTest, HomePoseHoldsTheGripperLevelInFront) {
  const VehicleParams p;
  const ArmPose home = ArmKinematics(p).Forward(p.home_arm);
  EXPECT_NEAR(home.pitch, 0, 1e-12);
  EXPECT_GT(home.x, 0.4);
}

TEST(ArmKinematicsTest, InverseReachesRandomReachableTargets) {
  const VehicleParams p;
  const ArmKinematics arm(p);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 1000; ++trial) {
    // A target is reachable by construction: the forward kinematics of angles within limits.
    const ArmPose target = arm.Forward(RandomAnglesWithinLimits(p, &rng));
    const IkResult ik = arm.Inverse(target, p.home_arm);
    ASSERT_TRUE(ik.ok()) << "trial " << trial << ": " << IkStatusName(ik.status);
    EXPECT_TRUE(arm.WithinLimits(ik.angles));
    const ArmPose reached = arm.Forward(ik.angles);
    EXPECT_NEAR(reached.x, target.x, 1e-9);
    EXPECT_NEAR(reached.z, target.z, 1e-9);
    EXPECT_NEAR(std::remainder(reached.pitch - target.pitch, 2 * M_PI), 0, 1e-9);
  }
}

TEST(ArmKinematicsTest, InverseRefusesTargetsOutOfReach) {
  const VehicleParams p;
  const ArmKinematics arm(p);
  EXPECT_EQ(arm.Inverse({1.2, -0.1, 0}, p.home_arm).status, IkStatus::kOutOfReach);
  // Folded tighter than the elbow allows to be near: the wrist point on the shoulder axis.
  const double l3 = p.arm[2].length;
  EXPECT_EQ(
      arm.Inverse({p.shoulder_position.x() + l3, p.shoulder_position.z(), 0}, p.home_arm).status,
      IkStatus::kOutOfReach);
  EXPECT_EQ(arm.Inverse({NAN, 0, 0}, p.home_arm).status, IkStatus::kInvalidInput);
}

TEST(ArmKinematicsTest, InverseRefusesTargetsBeyondJointLimits) {
  const VehicleParams p;
  const ArmKinematics arm(p);
  // Behind the shoulder at its height, gripper pointing back: the shoulder would need 2.25 rad.
  const ArmPose behind = {p.shoulder_position.x() - 0.3 - p.arm[2].length, p.shoulder_position.z(),
                          M_PI};
  EXPECT_EQ(arm.Inverse(behind, p.home_arm).status, IkStatus::kJointLimits);
}

TEST(ArmKinematicsTest, PitchFreedomFindsANearbyFeasiblePitch) {
  const VehicleParams p;
  const ArmKinematics arm(p);
  // Near full reach straight ahead the gripper must be nearly level: pitch 0.5 leaves the wrist
  // 0.567 m from the shoulder (links reach 0.56 m), pitch 0.3 leaves it at 0.559 m.
  const ArmPose target = {p.shoulder_position.x() + 0.64, p.shoulder_position.z(), 0.5};
  ASSERT_FALSE(arm.Inverse(target, p.home_arm).ok());
  const IkResult ik = arm.InverseWithPitchFreedom(target, 0.45, p.home_arm);
  ASSERT_TRUE(ik.ok()) << IkStatusName(ik.status);
  const ArmPose reached = arm.Forward(ik.angles);
  EXPECT_NEAR(reached.x, target.x, 1e-9);
  EXPECT_NEAR(reached.z, target.z, 1e-9);
}

TEST(ArmKinematicsTest, GravityTorquesAreTheGradientOfPotentialEnergy) {
  // One algorithm checked against another: tau = -dV/dq with V = M g z_com(q).
  const VehicleParams p;
  const ArmKinematics arm(p);
  std::mt19937 rng(5);
  const double payload = 0.2, h = 1e-6;
  for (int trial = 0; trial < 50; ++trial) {
    const ArmAngles q = RandomAnglesWithinLimits(p, &rng);
    const ArmAngles tau = arm.GravityTorques(q, payload);
    for (int i = 0; i < kNumArmJoints; ++i) {
      ArmAngles qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const MassState sp = VehicleMassState(p, qp, payload), sm = VehicleMassState(p, qm, payload);
      const double dV = p.gravity * (sp.mass * sp.com.z() - sm.mass * sm.com.z()) / (2 * h);
      EXPECT_NEAR(tau[i], -dV, 1e-6) << "joint " << i;
    }
  }
}

TEST(ArmKinematicsTest, GraspPosesLineUpAlongTheApproach) {
  const GraspPoses poses = PlanGraspPoses({0.5, -0.2}, 0.3, 0.1, 0.15);
  EXPECT_DOUBLE_EQ(poses.grasp.x, 0.5);
  EXPECT_NEAR(std::hypot(poses.grasp.x - poses.pre_grasp.x, poses.grasp.z - poses.pre_grasp.z), 0.1,
              1e-12);
  EXPECT_LT(poses.pre_grasp.x, poses.grasp.x);
  EXPECT_GT(poses.retract.z, poses.pre_grasp.z - 0.1);
}

TEST(ArmKinematicsTest, AGraspShortOfTheFruitStopsOnTheApproachLineAndKeepsThePreGrasp) {
  const GraspPoses centred = PlanGraspPoses({0.5, -0.2}, 0.3, 0.1, 0.15);
  const GraspPoses short_of = PlanGraspPoses({0.5, -0.2}, 0.3, 0.1, 0.15, 0.015);
  // 1.5 cm back towards the pre-grasp pose, along the approach, at the same pitch.
  EXPECT_NEAR(std::hypot(short_of.grasp.x - centred.grasp.x, short_of.grasp.z - centred.grasp.z),
              0.015, 1e-12);
  EXPECT_NEAR(
      std::hypot(short_of.grasp.x - centred.pre_grasp.x, short_of.grasp.z - centred.pre_grasp.z),
      0.085, 1e-12);
  EXPECT_DOUBLE_EQ(short_of.grasp.pitch, centred.grasp.pitch);
  EXPECT_DOUBLE_EQ(short_of.pre_grasp.x, centred.pre_grasp.x);
  EXPECT_DOUBLE_EQ(short_of.pre_grasp.z, centred.pre_grasp.z);
}

}  // namespace
}  // namespace ffd::controller
