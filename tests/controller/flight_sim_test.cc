// The SE(3) controller flying the vehicle in MuJoCo physics. The vehicle moves only through its
// rotor thrusts: initial conditions are set before the run, disturbances are external forces.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>

#include "controller/centre_of_mass.h"
#include "controller/flight_controller.h"
#include "controller/odometry_error_model.h"
#include "tests/controller/sim_harness.h"

namespace ffd::controller {
namespace {

double TiltOf(const Eigen::Quaterniond& q) {
  return std::acos(std::clamp((q.toRotationMatrix() * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
}

class FlightSimTest : public ::testing::Test {
 protected:
  FlightSimTest() : controller_(sim_.params(), Gains()) {}

  static FlightGains Gains() {
    FlightGains g;
    g.odometry_latency = OdometryErrorParams{}.latency;
    return g;
  }

  // Flies `seconds` holding `setpoint`, at the physics rate, odometry through `odometry`;
  // `each_step(t)` runs before each step (for disturbances and measurements).
  void Fly(double seconds, const FlatSetpoint& setpoint, OdometryErrorModel* odometry,
           const std::function<void(double)>& each_step) {
    const int steps = static_cast<int>(std::lround(seconds / sim_.dt()));
    for (int i = 0; i < steps; ++i) {
      const double t = sim_.time();
      const ArmAngles arm = sim_.Arm();
      const FlightOutput out =
          controller_.Update(t, odometry->Apply(t, sim_.Truth()), sim_.Imu(), setpoint,
                             VehicleMassState(sim_.params(), arm, 0));
      Command cmd;
      for (int r = 0; r < kNumRotors; ++r) cmd.rotor_thrust[r] = out.allocation.thrusts[r];
      cmd.arm_targets = sim_.params().home_arm;
      sim_.Apply(cmd);
      if (each_step) each_step(t);
      sim_.Step();
      ASSERT_FALSE(sim_.state().health().Diverged()) << "t = " << t;
    }
  }

  FlatSetpoint Hold(const Eigen::Vector3d& p) {
    FlatSetpoint s;
    s.position = p;
    return s;
  }

  testing::SimHarness sim_;
  FlightController controller_;
};

TEST_F(FlightSimTest, HoldsPositionWithin2cmRmsWithNominalOdometryErrors) {
  const Eigen::Vector3d start = sim_.Truth().position;
  const FlatSetpoint hold = Hold(start);
  OdometryErrorModel odometry(OdometryErrorParams{}, 2026);
  Fly(2.0, hold, &odometry, nullptr);  // settle: servo and motor transients, integral
  double sum2 = 0, peak = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  Fly(5.0, hold, &odometry, [&](double) {
    const Eigen::Vector3d error = sim_.Truth().position - start;
    const double e = error.norm();
    sum += error;
    sum2 += e * e;
    peak = std::max(peak, e);
    ++n;
  });
  const double rms = std::sqrt(sum2 / n);
  const Eigen::Vector3d mean = sum / n;
  const double jitter = std::sqrt(std::max(0.0, sum2 / n - mean.squaredNorm()));
  std::cout << "hover over 5 s, nominal odometry errors (seed 2026): RMS " << rms * 1000
            << " mm (about the mean " << jitter * 1000 << " mm), peak " << peak * 1000
            << " mm, mean offset " << mean.transpose() * 1000 << " mm, odometry bias "
            << odometry.bias().transpose() * 1000 << " mm\n";
  RecordProperty("hover_rms_mm", std::to_string(rms * 1000));
  EXPECT_LT(rms, 0.02);
}

// The same over ten odometry seeds (each its own bias, drift and noise): the worst RMS.
TEST(FlightSimSeedsTest, HoldsPositionWithin2cmRmsForEveryOdometrySeed) {
  double worst = 0, sum = 0;
  const int kSeeds = 10;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    testing::SimHarness sim;
    FlightGains gains;
    gains.odometry_latency = OdometryErrorParams{}.latency;
    FlightController controller(sim.params(), gains);
    OdometryErrorModel odometry(OdometryErrorParams{}, seed);
    FlatSetpoint hold;
    hold.position = sim.Truth().position;
    double sum2 = 0;
    int n = 0;
    for (int i = 0; i < static_cast<int>(7.0 / sim.dt()); ++i) {
      const double t = sim.time();
      const FlightOutput out = controller.Update(t, odometry.Apply(t, sim.Truth()), sim.Imu(), hold,
                                                 VehicleMassState(sim.params(), sim.Arm(), 0));
      Command cmd;
      for (int r = 0; r < kNumRotors; ++r) cmd.rotor_thrust[r] = out.allocation.thrusts[r];
      cmd.arm_targets = sim.params().home_arm;
      sim.Apply(cmd);
      sim.Step();
      if (t >= 2.0) {  // after 2 s of settling, 5 s measured
        sum2 += (sim.Truth().position - hold.position).squaredNorm();
        ++n;
      }
    }
    const double rms = std::sqrt(sum2 / n);
    worst = std::max(worst, rms);
    sum += rms;
    EXPECT_LT(rms, 0.02) << "seed " << seed;
  }
  std::cout << "hover RMS over " << kSeeds << " odometry seeds: mean " << sum / kSeeds * 1000
            << " mm, worst " << worst * 1000 << " mm\n";
}

TEST_F(FlightSimTest, HoldsPositionWithin5mmRmsWithPerfectOdometry) {
  const Eigen::Vector3d start = sim_.Truth().position;
  OdometryErrorModel odometry(OdometryErrorParams::Perfect(), 1);
  Fly(2.0, Hold(start), &odometry, nullptr);
  double sum2 = 0;
  int n = 0;
  Fly(5.0, Hold(start), &odometry, [&](double) {
    sum2 += (sim_.Truth().position - start).squaredNorm();
    ++n;
  });
  const double rms = std::sqrt(sum2 / n);
  std::cout << "hover over 5 s, perfect odometry: RMS " << rms * 1000 << " mm\n";
  EXPECT_LT(rms, 0.005);
}

TEST_F(FlightSimTest, RecoversFromA20DegreeTiltedStart) {
  const Eigen::Vector3d start = sim_.Truth().position;
  // Initial condition only: rolled 20 deg and pitched 10 deg before the first step.
  mjData* d = sim_.state().mj_data();
  const Eigen::Quaterniond tilted(Eigen::AngleAxisd(20 * M_PI / 180, Eigen::Vector3d::UnitX()) *
                                  Eigen::AngleAxisd(10 * M_PI / 180, Eigen::Vector3d::UnitY()));
  const int q = sim_.vehicle().root_qpos;
  d->qpos[q + 3] = tilted.w();
  d->qpos[q + 4] = tilted.x();
  d->qpos[q + 5] = tilted.y();
  d->qpos[q + 6] = tilted.z();
  mj_forward(sim_.state().mj_model(), d);
  OdometryErrorModel odometry(OdometryErrorParams{}, 7);
  double level_at = -1, settled_at = -1, peak_drop = 0;
  Fly(5.0, Hold(start), &odometry, [&](double t) {
    const RigidState s = sim_.Truth();
    if (level_at < 0 && TiltOf(s.orientation) < 2 * M_PI / 180) level_at = t;
    const double e = (s.position - start).norm();
    if (e > 0.05)
      settled_at = -1;
    else if (settled_at < 0)
      settled_at = t;
    peak_drop = std::max(peak_drop, start.z() - s.position.z());
  });
  std::cout << "tilted start (20 deg roll, 10 deg pitch): level (< 2 deg) after " << level_at
            << " s, back within 5 cm for good after " << settled_at << " s, height lost "
            << peak_drop * 1000 << " mm\n";
  EXPECT_GE(level_at, 0);
  EXPECT_LT(level_at, 0.5);
  EXPECT_GE(settled_at, 0);
  EXPECT_LT(settled_at, 3.0);
  EXPECT_LT(TiltOf(sim_.Truth().orientation), 2 * M_PI / 180);
}

TEST_F(FlightSimTest, RecoversFromALateralImpulse) {
  const Eigen::Vector3d start = sim_.Truth().position;
  OdometryErrorModel odometry(OdometryErrorParams{}, 8);
  Fly(1.0, Hold(start), &odometry, nullptr);
  // 1 N s sideways: 20 N along world y for 50 ms (0.43 m/s for the 2.3 kg vehicle).
  mjData* d = sim_.state().mj_data();
  const int body = sim_.vehicle().root_body;
  const double t_push = sim_.time();
  double peak = 0, settled_at = -1;
  Fly(4.0, Hold(start), &odometry, [&](double t) {
    d->xfrc_applied[6 * body + 1] = t < t_push + 0.05 ? 20.0 : 0.0;
    const double e = (sim_.Truth().position - start).norm();
    peak = std::max(peak, e);
    if (e > 0.03)
      settled_at = -1;
    else if (settled_at < 0)
      settled_at = t - t_push;
  });
  std::cout << "lateral impulse 1 N s: peak excursion " << peak * 1000
            << " mm, back within 3 cm for good after " << settled_at << " s\n";
  EXPECT_GT(peak, 0.05) << "the push must have moved it";
  EXPECT_LT(peak, 0.3);
  EXPECT_GE(settled_at, 0);
  EXPECT_LT(settled_at, 3.0);
}

TEST_F(FlightSimTest, FollowsAMinimumJerkSegmentWithTheArmMoving) {
  const Eigen::Vector3d start = sim_.Truth().position, goal = start + Eigen::Vector3d(1, 0.5, 0.3);
  const MinimumJerkSegment seg(start, 0, goal, 0.5, sim_.time(), TrajectoryLimits{});
  OdometryErrorModel odometry(OdometryErrorParams{}, 9);
  const int steps = static_cast<int>((seg.duration() + 2.0) / sim_.dt());
  double peak = 0;
  for (int i = 0; i < steps; ++i) {
    const double t = sim_.time();
    const FlatSetpoint sp = seg.Sample(t);
    // The arm stretches out while flying: the centre of mass moves forward.
    const double a = std::min(1.0, t / seg.duration());
    Command cmd;
    cmd.arm_targets = {0.6 * (1 - a), -1.2 * (1 - a), 0.6 * (1 - a)};
    const FlightOutput out = controller_.Update(t, odometry.Apply(t, sim_.Truth()), sim_.Imu(), sp,
                                                VehicleMassState(sim_.params(), sim_.Arm(), 0));
    for (int r = 0; r < kNumRotors; ++r) cmd.rotor_thrust[r] = out.allocation.thrusts[r];
    sim_.Apply(cmd);
    sim_.Step();
    peak = std::max(peak, (sim_.Truth().position - sp.position).norm());
  }
  const double final_error = (sim_.Truth().position - goal).norm();
  const double yaw = YawOf(sim_.Truth().orientation.toRotationMatrix());
  std::cout << "segment of " << (goal - start).norm() << " m in " << seg.duration()
            << " s with the arm stretching: peak tracking error " << peak * 1000
            << " mm, final error " << final_error * 1000 << " mm\n";
  EXPECT_LT(peak, 0.1);
  EXPECT_LT(final_error, 0.03);
  EXPECT_NEAR(yaw, 0.5, 0.03);
}

}  // namespace
}  // namespace ffd::controller
