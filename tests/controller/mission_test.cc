// Mission state transitions driven by synthetic observations: a vehicle that follows its set
// points exactly, a fruit the tracker sees at 33 Hz when visible, and a scripted gripper.
#include "controller/mission.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "controller/arm_kinematics.h"
#include "controller/flight_controller.h"
#include "controller/scan_pattern.h"

namespace ffd::controller {
namespace {

constexpr double kDt = 0.01;  // s, mission tick

class MissionTest : public ::testing::Test {
 protected:
  MissionTest() {
    params_.takeoff_height = 1.0;
    params_.scan = {{{0, 0, 1.5}, 0}, {{1.0, 0, 1.5}, 0}};
    params_.bin = {-1, 0, 0.5};
    in_.state.position = {0, 0, 0.5};
    in_.imu.accel = {0, 0, 9.81};
  }

  // Runs until `until(phase)` or `seconds` pass. The gripper closes at 0.05 m/s and touches the
  // fruit at 30 mm of travel when `fruit_in_gripper_`.
  void Run(Mission* mission, double seconds,
           const std::function<bool(MissionPhase)>& until = nullptr) {
    for (int i = 0; i < static_cast<int>(seconds / kDt); ++i) {
      in_.time = t_;
      if (i % 3 == 0) {
        std::vector<TargetMeasurement> m;
        // Seen from farther than near_range_: off by far_bias_ (the far views' error).
        const double range = (fruit_ - in_.state.position).norm();
        if (fruit_visible_)
          m.push_back({fruit_ + (range > near_range_ ? far_bias_ : Eigen::Vector3d::Zero().eval()),
                       1.0, 0.9});
        for (const Eigen::Vector3d& other : others_) m.push_back({other, 1.0, 0.9});
        tracker_.Update(t_, m);
      }
      in_.tracker = &tracker_;
      const MissionOutput out = mission->Step(in_);
      if (phases_.empty() || phases_.back() != MissionPhaseName(out.phase)) {
        phases_.push_back(MissionPhaseName(out.phase));
      }
      if (observer_) observer_(out);
      if (follow_) {
        in_.state.position = out.setpoint.position;
        in_.state.orientation =
            Eigen::AngleAxisd(out.setpoint.yaw + yaw_error_, Eigen::Vector3d::UnitZ());
      }
      in_.arm = out.arm_targets;
      const double travel_goal = fruit_in_gripper_ ? std::min(out.gripper, 0.03) : out.gripper;
      double& travel = in_.gripper.finger_travel;
      travel += std::clamp(travel_goal - travel, -0.05 * kDt, 0.05 * kDt);
      const bool touch = fruit_in_gripper_ && travel >= 0.03 - 1e-9 && out.gripper > 0.03;
      in_.gripper.touch_left = in_.gripper.touch_right = touch && !slip_ ? 2.0 : 0.0;
      t_ += kDt;
      if (until && until(out.phase)) return;
    }
  }

  int TicksInside(const CollisionWorld* world, const std::set<MissionPhase>& phases,
                  const std::function<bool(const Eigen::Vector3d&)>& inside, int* ticks);

  Outcome OnlyOutcome(const Mission& mission) {
    EXPECT_EQ(mission.attempts().size(), 1u);
    return mission.attempts().empty() ? Outcome::kTimeout : mission.attempts()[0].outcome;
  }

  VehicleParams vehicle_;
  MissionParams params_;
  MissionInput in_;
  TargetTracker tracker_;
  Eigen::Vector3d fruit_ = {1.6, 0.1, 1.4};
  Eigen::Vector3d far_bias_ = Eigen::Vector3d::Zero();
  double near_range_ = 0;
  std::vector<Eigen::Vector3d> others_;                 // more fruit, always visible
  std::function<void(const MissionOutput&)> observer_;  // every tick's output
  bool fruit_visible_ = true, fruit_in_gripper_ = true, slip_ = false, follow_ = true;
  double yaw_error_ = 0;  // rad, the vehicle's yaw off its set point's
  double t_ = 0;
  std::vector<std::string> phases_;
};

TEST_F(MissionTest, APickRunsThroughEveryPhaseToSuccess) {
  Mission mission(vehicle_, params_);
  Run(&mission, 60, [&](MissionPhase) { return !mission.attempts().empty(); });
  EXPECT_EQ(OnlyOutcome(mission), Outcome::kSuccess);
  const std::vector<std::string> expected = {"take_off", "search", "select",  "approach", "reach",
                                             "grasp",    "pull",   "retreat", "drop",     "search"};
  EXPECT_EQ(phases_, expected);
}

TEST_F(MissionTest, ApproachStopsWithTheFruitAtTheGraspCentre) {
  Mission mission(vehicle_, params_);
  Run(&mission, 60, [](MissionPhase p) { return p == MissionPhase::kReach; });
  ASSERT_EQ(mission.phase(), MissionPhase::kReach);
  const Eigen::Vector3d in_body =
      in_.state.orientation.toRotationMatrix().transpose() * (fruit_ - in_.state.position);
  EXPECT_NEAR(in_body.x(), params_.grasp_pose.x, 0.02);
  EXPECT_NEAR(in_body.y(), 0, 0.02);
  EXPECT_NEAR(in_body.z(), params_.grasp_pose.z, 0.02);
}

// The fingers close with the grasp centre grasp_depth_offset short of the fruit along the
// approach, so that the palm clears a fruit whose target came out too deep.
TEST_F(MissionTest, TheFingersCloseWithTheGraspCentreShortOfTheFruit) {
  for (const double offset : {0.0, 0.015}) {
    MissionParams params = params_;
    params.grasp_depth_offset = offset;
    Mission mission(vehicle_, params);
    Run(&mission, 60, [](MissionPhase p) { return p == MissionPhase::kGrasp; });
    ASSERT_EQ(mission.phase(), MissionPhase::kGrasp) << "offset " << offset;
    const ArmPose hand = ArmKinematics(vehicle_).Forward(in_.arm);
    const Eigen::Matrix3d r = in_.state.orientation.toRotationMatrix();
    const Eigen::Vector3d to_fruit =
        fruit_ - (in_.state.position + r * Eigen::Vector3d(hand.x, 0, hand.z));
    EXPECT_NEAR(to_fruit.dot(r.col(0)), offset, 0.004) << "offset " << offset;
    EXPECT_NEAR(to_fruit.z(), 0, 0.004) << "offset " << offset;
  }
}

TEST_F(MissionTest, NoDetectionWhenTheScanFindsNothing) {
  fruit_visible_ = false;
  Mission mission(vehicle_, params_);
  Run(&mission, 30, [](MissionPhase p) { return p == MissionPhase::kDone; });
  EXPECT_EQ(mission.phase(), MissionPhase::kDone);
  EXPECT_EQ(OnlyOutcome(mission), Outcome::kNoDetection);
}

TEST_F(MissionTest, LostTrackWhenTheFruitVanishesOnApproach) {
  Mission mission(vehicle_, params_);
  Run(&mission, 60, [](MissionPhase p) { return p == MissionPhase::kApproach; });
  fruit_visible_ = false;
  Run(&mission, 5, [&](MissionPhase) { return !mission.attempts().empty(); });
  EXPECT_EQ(OnlyOutcome(mission), Outcome::kLostTrack);
  EXPECT_EQ(mission.phase(), MissionPhase::kRetreat);
}

// Close to the stop the open fingers hide the fruit: unseen there, the approach goes on to the
// reach with the target as last seen instead of ending as lost_track (as it does when hidden
// farther out, or with gripper_hides_within 0).
TEST_F(MissionTest, TheFruitMayGoUnseenInTheCorridorsLastStretch) {
  params_.lost_track_timeout = 0.3;  // shorter than the last 10 cm and the dwell take
  auto hide_near_stop = [&](double hides_within) {
    MissionParams params = params_;
    params.gripper_hides_within = hides_within;
    Mission mission(vehicle_, params);
    auto to_stop = [&]() {
      const Eigen::Vector3d in_body =
          in_.state.orientation.toRotationMatrix().transpose() * (fruit_ - in_.state.position);
      return in_body.x() - params_.grasp_pose.x;
    };
    fruit_visible_ = true;
    Run(&mission, 60, [&](MissionPhase p) {
      return p == MissionPhase::kApproach && mission.plan().status == ApproachStatus::kFound &&
             (in_.state.position - mission.plan().start).norm() > 0.5 && to_stop() < 0.1;
    });
    EXPECT_EQ(mission.phase(), MissionPhase::kApproach);
    fruit_visible_ = false;
    Run(&mission, 10,
        [&](MissionPhase p) { return p == MissionPhase::kReach || !mission.attempts().empty(); });
    EXPECT_LT((mission.target() - fruit_).norm(), 0.01);
    return mission.attempts().empty() ? mission.phase() == MissionPhase::kReach : false;
  };
  EXPECT_TRUE(hide_near_stop(params_.gripper_hides_within));
  tracker_ = TargetTracker();
  in_ = MissionInput();
  in_.state.position = {0, 0, 0.5};
  in_.imu.accel = {0, 0, 9.81};
  EXPECT_FALSE(hide_near_stop(0)) << "lost_track without the allowance";
}

TEST_F(MissionTest, MissedGraspWhenTheFingersCloseOnNothing) {
  fruit_in_gripper_ = false;
  Mission mission(vehicle_, params_);
  Run(&mission, 60, [&](MissionPhase) { return !mission.attempts().empty(); });
  EXPECT_EQ(OnlyOutcome(mission), Outcome::kMissedGrasp);
  // Tried twice: the first miss backed off to the corridor and approached again.
  ASSERT_EQ(mission.retried().size(), static_cast<size_t>(params_.max_retries));
  EXPECT_EQ(mission.retried()[0].outcome, Outcome::kMissedGrasp);
  EXPECT_EQ(std::count(phases_.begin(), phases_.end(), "grasp"), 1 + params_.max_retries);
}

TEST_F(MissionTest, SlippedWhenTouchIsLostWhilePulling) {
  params_.max_retries = 0;
  Mission mission(vehicle_, params_);
  Run(&mission, 60, [](MissionPhase p) { return p == MissionPhase::kPull; });
  slip_ = true;
  Run(&mission, 2, [&](MissionPhase) { return !mission.attempts().empty(); });
  EXPECT_EQ(OnlyOutcome(mission), Outcome::kSlipped);
  EXPECT_TRUE(mission.retried().empty());
}

// A slip is retried within the same attempt: back to the corridor's start, approach, grasp, pull.
TEST_F(MissionTest, ASlipIsRetriedAndTheSecondTryCanSucceed) {
  Mission mission(vehicle_, params_);
  Run(&mission, 60, [](MissionPhase p) { return p == MissionPhase::kPull; });
  slip_ = true;
  Run(&mission, 2, [](MissionPhase p) { return p == MissionPhase::kRetreat; });
  ASSERT_EQ(mission.phase(), MissionPhase::kRetreat);
  EXPECT_TRUE(mission.attempts().empty()) << "the attempt stays open for the retry";
  EXPECT_TRUE(mission.attempt_open());
  slip_ = false;
  Run(&mission, 60, [&](MissionPhase) { return !mission.attempts().empty(); });
  EXPECT_EQ(OnlyOutcome(mission), Outcome::kSuccess);
  ASSERT_EQ(mission.retried().size(), 1u);
  EXPECT_EQ(mission.retried()[0].outcome, Outcome::kSlipped);
  const std::vector<std::string> expected = {"take_off", "search", "select",  "approach", "reach",
                                             "grasp",    "pull",   "retreat", "approach", "reach",
                                             "grasp",    "pull",   "retreat", "drop",     "search"};
  EXPECT_EQ(phases_, expected);
}

// Once the stem has broken a slip drops the fruit: the attempt ends as slipped, where a retry
// flew back to an empty stem and ended as lost_track.
TEST_F(MissionTest, ASlipAfterTheStemBrokeIsNotRetried) {
  Mission mission(vehicle_, params_);
  Run(&mission, 60, [&](MissionPhase p) { return p == MissionPhase::kRetreat; });
  ASSERT_EQ(mission.phase(), MissionPhase::kRetreat);
  ASSERT_TRUE(mission.attempt_open()) << "retreating with the fruit";
  slip_ = true;
  Run(&mission, 2, [&](MissionPhase) { return !mission.attempts().empty(); });
  EXPECT_EQ(OnlyOutcome(mission), Outcome::kSlipped);
  EXPECT_TRUE(mission.retried().empty());
}

// Far views place the fruit 2 cm off; the dwell at the stop lets the close-range detections
// correct the target before the arm reaches (and the target is frozen).
// The open fingers stop short of the fruit by its radius and 3 sigma beyond their reach.
TEST_F(MissionTest, ThePreGraspStandoffClearsTheFruitByThreeSigmaPastTheFingers) {
  Mission mission(vehicle_, params_);
  std::vector<ArmAngles> approach_arm;
  observer_ = [&](const MissionOutput& out) {
    if (out.phase == MissionPhase::kApproach) approach_arm.push_back(out.arm_targets);
  };
  Run(&mission, 60, [](MissionPhase p) { return p == MissionPhase::kReach; });
  ASSERT_FALSE(approach_arm.empty());
  const ArmPose pre = ArmKinematics(vehicle_).Forward(approach_arm.back());
  const double standoff = std::hypot(params_.grasp_pose.x - pre.x, params_.grasp_pose.z - pre.z);
  EXPECT_GE(standoff,
            params_.finger_reach + params_.fruit_radius + 3 * params_.target_sigma - 1e-3);
  EXPECT_LE(standoff, params_.max_pre_grasp_standoff + 1e-3);
}

// A vehicle holding its yaw 2 degrees off the set point puts the grasp centre 2 cm sideways of
// the fruit at the stop: the set point is trimmed sideways until the fruit is between the pads.
// Without the trim the arm never reaches, as a pad would push the fruit off its stem.
TEST_F(MissionTest, ASidewaysMissAtTheStopIsTrimmedOutBeforeTheArmReaches) {
  yaw_error_ = 0.035;
  Mission mission(vehicle_, params_);
  Run(&mission, 60, [](MissionPhase p) { return p == MissionPhase::kGrasp; });
  ASSERT_EQ(mission.phase(), MissionPhase::kGrasp);
  const Eigen::Vector3d in_body =
      in_.state.orientation.toRotationMatrix().transpose() * (fruit_ - in_.state.position);
  EXPECT_LT(std::abs(in_body.y()), 0.004);

  MissionParams untrimmed = params_;
  untrimmed.sideways_trim_rate = 0;
  Mission stuck(vehicle_, untrimmed);
  t_ = 0;
  tracker_ = TargetTracker();
  in_ = MissionInput();
  in_.state.position = {0, 0, 0.5};
  in_.imu.accel = {0, 0, 9.81};
  phases_.clear();
  Run(&stuck, 60, [&](MissionPhase) { return !stuck.attempts().empty(); });
  EXPECT_EQ(OnlyOutcome(stuck), Outcome::kTimeout);
  EXPECT_EQ(std::count(phases_.begin(), phases_.end(), "grasp"), 0);
}

TEST_F(MissionTest, TheDwellAtTheStopRefinesTheTargetFromCloseRangeDetections) {
  far_bias_ = {0, 0.02, 0.0};
  near_range_ = 0.6;  // the stop is 0.56 m from the fruit: only the last few centimetres are near
  auto error_at_reach = [&](double dwell) {
    MissionParams params = params_;
    params.stop_dwell = dwell;
    Mission mission(vehicle_, params);
    Run(&mission, 60, [](MissionPhase p) { return p == MissionPhase::kReach; });
    EXPECT_EQ(mission.phase(), MissionPhase::kReach);
    return (mission.target() - fruit_).norm();
  };
  const double with_dwell = error_at_reach(params_.stop_dwell);
  tracker_ = TargetTracker();
  in_ = MissionInput();
  in_.state.position = {0, 0, 0.5};
  in_.imu.accel = {0, 0, 9.81};
  const double without = error_at_reach(0);
  EXPECT_LT(with_dwell, 0.006);
  EXPECT_GT(without, with_dwell + 0.003);
}

TEST_F(MissionTest, StemNotBrokenWhenThePullStaysAboveTheForceLimit) {
  Mission mission(vehicle_, params_);
  Run(&mission, 60, [](MissionPhase p) { return p == MissionPhase::kPull; });
  follow_ = false;  // the stem holds the vehicle where it is
  in_.pull_force = params_.max_pull_force + 5;
  const double pull_from = t_;
  Run(&mission, 3, [&](MissionPhase) { return !mission.attempts().empty(); });
  EXPECT_EQ(OnlyOutcome(mission), Outcome::kStemNotBroken);
  // Aborted once the force has stayed above the limit for pull_force_time, not before.
  EXPECT_NEAR(mission.attempts().back().end_time - pull_from, params_.pull_force_time, 0.05);
}

TEST_F(MissionTest, UnreachableWhenEveryCorridorIsBlocked) {
  std::vector<StaticObstacle> cage;
  for (int i = 0; i < 4; ++i) {
    const double a = i * M_PI / 2;
    cage.push_back(StaticObstacle::Box(
        fruit_ + 0.3 * Eigen::Vector3d(std::cos(a), std::sin(a), 0),
        {0.02 + 0.3 * std::abs(std::sin(a)), 0.02 + 0.3 * std::abs(std::cos(a)), 1}));
  }
  const CollisionWorld world(cage);
  Mission mission(vehicle_, params_, &world);
  Run(&mission, 30, [&](MissionPhase) { return !mission.attempts().empty(); });
  // Passed over at selection, and, as the scan found nothing else, the mission's one attempt.
  EXPECT_EQ(OnlyOutcome(mission), Outcome::kUnreachable);
  ASSERT_EQ(mission.skipped().size(), 1u);
  EXPECT_EQ(mission.phase(), MissionPhase::kDone);
  EXPECT_EQ(std::count(phases_.begin(), phases_.end(), "approach"), 0);
}

// Flies one pick to its end from a fresh take-off, planning against `world` (null: blind), and
// counts the ticks in `phases` (and all of them in `ticks`) whose set point puts the body box
// inside an obstacle, as `inside` says from the box's centre.
int MissionTest::TicksInside(const CollisionWorld* world, const std::set<MissionPhase>& phases,
                             const std::function<bool(const Eigen::Vector3d&)>& inside,
                             int* ticks) {
  tracker_ = TargetTracker();
  in_ = MissionInput();
  in_.state.position = {0, 0, 0.5};
  in_.imu.accel = {0, 0, 9.81};
  const VehicleEnvelope envelope;
  int count = 0;
  *ticks = 0;
  observer_ = [&](const MissionOutput& out) {
    if (!phases.count(out.phase)) return;
    ++*ticks;
    count += inside(out.setpoint.position + envelope.body_centre);
  };
  Mission mission(vehicle_, params_, world);
  Run(&mission, 120, [&](MissionPhase) { return !mission.attempts().empty(); });
  EXPECT_EQ(OnlyOutcome(mission), Outcome::kSuccess);
  observer_ = nullptr;
  return count;
}

// A wall between the face and the bin: the flight to the bin goes over it by a via point rather
// than straight through it (the unswept drop flight ended orchard attempts in collision).
TEST_F(MissionTest, TheFlightToTheBinGoesAroundKnownStructure) {
  const Eigen::Vector3d wall_centre(-0.7, 0, 0.95), wall_half(0.05, 1.0, 0.35);
  const CollisionWorld world({StaticObstacle::Box(wall_centre, wall_half)});
  const Eigen::Vector3d body_half = VehicleEnvelope().body_half_extents;
  auto in_wall = [&](const Eigen::Vector3d& c) {
    return (((c - wall_centre).cwiseAbs() - wall_half - body_half).array() < 0).all();
  };
  int drop_ticks = 0;
  EXPECT_EQ(TicksInside(&world, {MissionPhase::kDrop}, in_wall, &drop_ticks), 0)
      << "flew through the wall";
  EXPECT_GT(drop_ticks, 100);
  // Without the world the same flight goes straight through it.
  EXPECT_GT(TicksInside(nullptr, {MissionPhase::kDrop}, in_wall, &drop_ticks), 0);
}

// A crown (foliage) between the corridor's start and the bin, and the fruit on another crown:
// the corridor goes into the fruit's crown, while the flight to the bin keeps out of the one in
// the way (orchard flights to the bin and between faces cut through crowns, where branches
// lie a few centimetres off the line: collisions in transit, issue 17).
TEST_F(MissionTest, FlightsBetweenFacesKeepOutOfFoliage) {
  const Eigen::Vector3d crown_centre(-0.6, 0, 1.2), crown_axes(0.18, 1.0, 0.45);
  StaticObstacle in_the_way = StaticObstacle::Ellipsoid(crown_centre, crown_axes);
  StaticObstacle holding_the_fruit =
      StaticObstacle::Ellipsoid(fruit_ + Eigen::Vector3d(0.5, 0, 0), {0.55, 0.55, 0.55});
  in_the_way.foliage = holding_the_fruit.foliage = true;
  const CollisionWorld world({in_the_way, holding_the_fruit});
  const Eigen::Vector3d grown = crown_axes + VehicleEnvelope().body_half_extents;
  auto in_crown = [&](const Eigen::Vector3d& c) {
    return (c - crown_centre).cwiseQuotient(grown).norm() < 1;  // the crown grown by the box
  };
  const std::set<MissionPhase> transit = {MissionPhase::kDrop, MissionPhase::kSearch};
  int transit_ticks = 0;
  EXPECT_EQ(TicksInside(&world, transit, in_crown, &transit_ticks), 0) << "flew through the crown";
  EXPECT_GT(transit_ticks, 100);
  EXPECT_GT(TicksInside(nullptr, transit, in_crown, &transit_ticks), 0);
}

// Of two fruit, the nearer one is caged: it is skipped before committing, and the other picked.
TEST_F(MissionTest, SkipsAnUnreachableFruitAndPicksAReachableOne) {
  const Eigen::Vector3d caged = {1.2, -0.9, 1.4};
  ASSERT_LT((caged - params_.scan[0].position).norm(), (fruit_ - params_.scan[0].position).norm());
  others_ = {caged};
  std::vector<StaticObstacle> cage;
  for (int i = 0; i < 4; ++i) {
    const double a = i * M_PI / 2;
    cage.push_back(StaticObstacle::Box(
        caged + 0.3 * Eigen::Vector3d(std::cos(a), std::sin(a), 0),
        {0.02 + 0.3 * std::abs(std::sin(a)), 0.02 + 0.3 * std::abs(std::cos(a)), 1}));
  }
  const CollisionWorld world(cage);
  Mission mission(vehicle_, params_, &world);
  Run(&mission, 60, [&](MissionPhase) { return !mission.attempts().empty(); });
  EXPECT_EQ(OnlyOutcome(mission), Outcome::kSuccess);
  ASSERT_EQ(mission.skipped().size(), 1u);
  EXPECT_LT((mission.skipped()[0].target - caged).norm(), 0.02);
  EXPECT_LT((mission.attempts()[0].target - fruit_).norm(), 0.02);
}

TEST_F(MissionTest, CrashWhenTheVehicleTipsOver) {
  Mission mission(vehicle_, params_);
  Run(&mission, 60, [](MissionPhase p) { return p == MissionPhase::kApproach; });
  follow_ = false;
  in_.state.orientation = Eigen::AngleAxisd(1.5, Eigen::Vector3d::UnitX());
  Run(&mission, 0.05);
  EXPECT_EQ(mission.phase(), MissionPhase::kDone);
  EXPECT_EQ(OnlyOutcome(mission), Outcome::kCrash);
}

TEST(ScanPatternTest, SpinLooksAllRoundAndRowsAlternate) {
  const std::vector<ScanWaypoint> spin = SpinScan({0, 0, 2}, 6);
  ASSERT_EQ(spin.size(), 7u);
  EXPECT_NEAR(std::remainder(spin[3].yaw - M_PI, 2 * M_PI), 0, 1e-12);
  const std::vector<ScanWaypoint> rows = RowScan({0, 0, 2}, {3, 0, 2}, {0, 0, -0.4}, 3, 1.57);
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_DOUBLE_EQ(rows[1].position.x(), 3);
  EXPECT_DOUBLE_EQ(rows[2].position.x(), 3) << "the second row starts where the first ended";
  EXPECT_DOUBLE_EQ(rows[2].position.z(), 1.6);
}

}  // namespace
}  // namespace ffd::controller
