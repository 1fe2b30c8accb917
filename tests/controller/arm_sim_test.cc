// Arm reach accuracy in MuJoCo: IK set points, servo sag compensated by gravity feedforward, the
// grasp centre measured at rest with the vehicle on a test stand (welded to the world).
#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "controller/arm_kinematics.h"
#include "tests/controller/sim_harness.h"

namespace ffd::controller {
namespace {

using RowMatrix3d = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

class ArmSimTest : public ::testing::Test {
 protected:
  ArmSimTest()
      : sim_(testing::VehicleScene("",
                                   R"(<equality><weld name="stand" body1="vehicle"/></equality>)")),
        arm_(sim_.params()) {}

  // Grasp centre in the body frame after holding `targets` for 1.5 s.
  Eigen::Vector3d SettleAt(const ArmAngles& targets) {
    Command cmd;
    cmd.arm_targets = targets;
    for (int i = 0; i < static_cast<int>(1.5 / sim_.dt()); ++i) {
      sim_.Apply(cmd);
      sim_.Step();
    }
    const mjData* d = sim_.state().mj_data();
    const int b = sim_.vehicle().root_body;
    const RowMatrix3d R = Eigen::Map<const RowMatrix3d>(d->xmat + 9 * b);
    return R.transpose() * (Eigen::Vector3d(d->site_xpos + 3 * sim_.vehicle().grasp_site) -
                            Eigen::Vector3d(d->xpos + 3 * b));
  }

  testing::SimHarness sim_;
  ArmKinematics arm_;
};

TEST_F(ArmSimTest, ReachesIkTargetsWithin5mmAtRest) {
  std::mt19937 rng(17);
  // Targets in the working region in front of the rotors: 0.35-0.6 m ahead, 0.35 m below to
  // 0.1 m above the plate, gripper pitched -0.5 to 0.8 rad.
  std::uniform_real_distribution<double> ux(0.35, 0.6), uz(-0.35, 0.1), up(-0.5, 0.8);
  double worst = 0, worst_raw = 0;
  int solved = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const ArmPose target{ux(rng), uz(rng), up(rng)};
    const IkResult ik = arm_.Inverse(target, sim_.params().home_arm);
    if (!ik.ok()) continue;
    ++solved;
    const Eigen::Vector3d want(target.x, 0, target.z);
    const double err = (SettleAt(arm_.SagCompensated(ik.angles, 0)) - want).norm();
    const double raw = (SettleAt(ik.angles) - want).norm();
    worst = std::max(worst, err);
    worst_raw = std::max(worst_raw, raw);
    EXPECT_LT(err, 0.005) << "trial " << trial << " target " << target.x << " " << target.z;
  }
  std::cout << solved << " IK targets at rest: worst grasp-centre error " << worst * 1000
            << " mm with gravity feedforward, " << worst_raw * 1000 << " mm without\n";
  EXPECT_GE(solved, 8);
}

}  // namespace
}  // namespace ffd::controller
