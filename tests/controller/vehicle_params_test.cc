#include <gtest/gtest.h>

#include "controller/centre_of_mass.h"
#include "tests/controller/sim_harness.h"

namespace ffd::controller {
namespace {

// The nominal defaults in vehicle_params.h must describe the MJCF (one source of truth: the
// MJCF; the defaults are checked against it here).
TEST(VehicleParamsTest, DefaultsMatchTheMjcf) {
  const testing::SimHarness sim;
  const VehicleParams& s = sim.params();
  const VehicleParams n;
  EXPECT_NEAR(s.mass, n.mass, 1e-3);
  EXPECT_LT((s.inertia - n.inertia).norm(), 2e-4) << s.inertia;
  EXPECT_NEAR(s.base_mass, n.base_mass, 1e-3);
  EXPECT_LT((s.base_com - n.base_com).norm(), 1e-3) << s.base_com.transpose();
  EXPECT_LT((s.shoulder_position - n.shoulder_position).norm(), 1e-9);
  for (int i = 0; i < kNumRotors; ++i) {
    EXPECT_LT((s.rotors[i].position - n.rotors[i].position).norm(), 1e-9);
    EXPECT_EQ(s.rotors[i].spin, n.rotors[i].spin);
  }
  EXPECT_DOUBLE_EQ(s.yaw_moment_per_thrust, n.yaw_moment_per_thrust);
  EXPECT_DOUBLE_EQ(s.max_thrust, n.max_thrust);
  EXPECT_DOUBLE_EQ(s.motor_time_constant, n.motor_time_constant);
  for (int i = 0; i < kNumArmJoints; ++i) {
    EXPECT_NEAR(s.arm[i].length, n.arm[i].length, 1e-9) << "link " << i;
    EXPECT_NEAR(s.arm[i].mass, n.arm[i].mass, 1e-6) << "link " << i;
    EXPECT_LT((s.arm[i].com - n.arm[i].com).norm(), 1e-3)
        << "link " << i << ": " << s.arm[i].com.transpose();
    EXPECT_DOUBLE_EQ(s.arm[i].joint_min, n.arm[i].joint_min);
    EXPECT_DOUBLE_EQ(s.arm[i].joint_max, n.arm[i].joint_max);
    EXPECT_DOUBLE_EQ(s.arm[i].servo_stiffness, n.arm[i].servo_stiffness);
    EXPECT_DOUBLE_EQ(s.home_arm[i], n.home_arm[i]);
  }
  EXPECT_LT((s.T_body_camera.matrix() - n.T_body_camera.matrix()).norm(), 1e-3)
      << s.T_body_camera.matrix();
}

TEST(VehicleParamsTest, MassModelMatchesMujocoAtAnyArmPose) {
  testing::SimHarness sim;
  const mjModel* m = sim.state().mj_model();
  mjData* d = sim.state().mj_data();
  const sim::Vehicle& v = sim.vehicle();
  const ArmAngles poses[] = {sim.params().home_arm, {0, 0, 0}, {1.2, 0.5, -1.0}, {-0.5, 1.5, 1.2}};
  for (const ArmAngles& q : poses) {
    for (int i = 0; i < kNumArmJoints; ++i) d->qpos[m->jnt_qposadr[v.arm_joints[i]]] = q[i];
    mj_forward(m, d);
    const Eigen::Vector3d truth = Eigen::Vector3d(d->subtree_com + 3 * v.root_body) -
                                  Eigen::Vector3d(d->xpos + 3 * v.root_body);
    const MassState model = VehicleMassState(sim.params(), q, 0);
    EXPECT_LT((model.com - truth).norm(), 1e-6) << truth.transpose();
    // Inertia about the com, from MuJoCo's bodies (parallel axis theorem); the model treats the
    // links as point masses, so it may differ by their own rotational inertia (~1e-3 kg m^2).
    const Eigen::Vector3d com_world(d->subtree_com + 3 * v.root_body);
    Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
    for (int b = 1; b < m->nbody; ++b) {
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Ri(d->ximat + 9 * b);
      const Eigen::Vector3d r = Eigen::Vector3d(d->xipos + 3 * b) - com_world;
      J += Ri * Eigen::Vector3d(m->body_inertia + 3 * b).asDiagonal() * Ri.transpose() +
           m->body_mass[b] * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
    }
    EXPECT_LT((model.inertia - J).norm(), 2e-3)
        << "arm " << q[0] << " " << q[1] << " " << q[2] << "\n"
        << model.inertia << "\n"
        << J;
  }
}

}  // namespace
}  // namespace ffd::controller
