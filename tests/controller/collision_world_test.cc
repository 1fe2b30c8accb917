#include "controller/collision_world.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ffd::controller {
namespace {

Eigen::Isometry3d At(const Eigen::Vector3d& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = p;
  return T;
}

TEST(CollisionWorldTest, RaysStopAtTheFirstObstacle) {
  const CollisionWorld world({StaticObstacle::Box({1, 0, 1}, {0.1, 0.5, 0.5}, 7),
                              StaticObstacle::Sphere({2, 0, 1}, 0.2, 8)});
  const RayHit hit = world.Ray({0, 0, 1}, {3, 0, 1});
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.obstacle_id, 7);
  EXPECT_NEAR(hit.point.x(), 0.9, 1e-3);
  EXPECT_FALSE(world.Ray({0, 1, 1}, {3, 1, 1}).hit) << "beside the box";
}

TEST(CollisionWorldTest, LineOfSightIgnoresTheTargetsOwnSurroundings) {
  // A branch (capsule) just behind the fruit, and a trunk (cylinder) in front of another.
  const CollisionWorld world({StaticObstacle::Capsule({1.03, -0.5, 1}, {1.03, 0.5, 1}, 0.02, 1),
                              StaticObstacle::Cylinder({0.5, 1, 0}, {0.5, 1, 3}, 0.15, 2)});
  // The fruit (centre x = 1.06, radius 0.04) rests on the branch (x 1.01 to 1.05).
  EXPECT_TRUE(world.LineOfSight({0, 0, 1}, {1.06, 0, 1}, 0.06)) << "the branch holds the fruit";
  EXPECT_FALSE(world.LineOfSight({0, 0, 1}, {1.06, 0, 1}, 0.0));
  EXPECT_FALSE(world.LineOfSight({0, 2, 1}, {1.0, 0, 1}, 0.04)) << "trunk in the way";
}

TEST(CollisionWorldTest, SweepFindsTheFirstContactAlongTheMotion) {
  const CollisionWorld world({StaticObstacle::Box({2, 0, 0}, {0.1, 1, 1}, 3)});
  const SweepHit hit = world.SweepBox({0.2, 0.2, 0.2}, At({0, 0, 0}), At({4, 0, 0}));
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.obstacle_id, 3);
  // Contact when the box's front face (x + 0.2) meets the wall (x = 1.9): x = 1.7 of 4.
  EXPECT_NEAR(hit.fraction, 1.7 / 4, 0.02);
  EXPECT_FALSE(world.SweepBox({0.2, 0.2, 0.2}, At({0, 2, 0}), At({4, 2, 0})).hit);
  const SweepHit inside = world.SweepCapsule(0.1, 0.2, At({2, 0, 0}), At({2, 0.5, 0}));
  EXPECT_TRUE(inside.hit) << "starting inside an obstacle";
  EXPECT_EQ(inside.fraction, 0);
}

// A crown (foliage) holds a fruit at its surface: flights between faces see the crown, the
// corridor into it and the camera's sight line do not; its hull holds the whole ellipsoid.
TEST(CollisionWorldTest, FoliageIsSeenOnlyByTheQueriesThatAskForIt) {
  StaticObstacle crown = StaticObstacle::Ellipsoid({0, 0, 1.5}, {0.8, 0.8, 0.6}, 5);
  crown.foliage = true;
  const CollisionWorld world({crown});
  EXPECT_FALSE(world.Ray({-2, 0, 1.5}, {2, 0, 1.5}).hit);
  const Eigen::Vector3d through_from(-2, 0, 1.5), through_to(2, 0, 1.5);
  EXPECT_FALSE(world.SweepBox({0.1, 0.1, 0.1}, At(through_from), At(through_to)).hit);
  const SweepHit hit = world.SweepBox({0.1, 0.1, 0.1}, At(through_from), At(through_to),
                                      Obstacles::kStructureAndFoliage);
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.obstacle_id, 5);
  // The box's front meets the ellipsoid's x = -0.8 at x = -0.9, or a little before (the hull
  // lies outside the ellipsoid, by under 4 %).
  EXPECT_LT(hit.fraction * 4 - 2, -0.9 + 1e-3);
  EXPECT_GT(hit.fraction * 4 - 2, -0.9 - 0.04);
  // Just above its top (1.5 + 0.6) and beside its side: clear.
  for (const Eigen::Vector3d& offset : {Eigen::Vector3d(0, 0, 0.75), Eigen::Vector3d(0, 0.95, 0)}) {
    EXPECT_FALSE(world
                     .SweepBox({0.1, 0.1, 0.1}, At(through_from + offset), At(through_to + offset),
                               Obstacles::kStructureAndFoliage)
                     .hit)
        << offset.transpose();
  }
  ApproachQuery query;
  query.fruit = {-0.8, 0, 1.4};
  query.preferred_yaw = 0;
  EXPECT_EQ(world.ChooseApproach(query, VehicleEnvelope{}).status, ApproachStatus::kFound);
}

TEST(CollisionWorldTest, ChoosesTheOpenSideOfATrunk) {
  // The fruit hangs 10 cm in front (-x side) of a trunk, with a hedge row on either side (+-y);
  // preferring to come from +x (yaw pi, flying towards -x) is blocked by the trunk.
  const Eigen::Vector3d fruit(0, 0, 1.5);
  const CollisionWorld world({
      StaticObstacle::Cylinder({0.25, 0, 0}, {0.25, 0, 3}, 0.15, 1),
      StaticObstacle::Box({0, 1.2, 1.5}, {2, 0.2, 1.5}, 2),
      StaticObstacle::Box({0, -1.2, 1.5}, {2, 0.2, 1.5}, 3),
  });
  ApproachQuery query;
  query.fruit = fruit;
  query.preferred_yaw = M_PI;
  const ApproachPlan plan = world.ChooseApproach(query, VehicleEnvelope{});
  ASSERT_EQ(plan.status, ApproachStatus::kFound);
  // Flying in along +x (yaw near 0), from the open side.
  EXPECT_LT(std::abs(std::remainder(plan.yaw, 2 * M_PI)), M_PI / 3) << plan.yaw;
  EXPECT_LT(plan.start.x(), plan.stop.x());
  EXPECT_FALSE(world.SweepVehicle(VehicleEnvelope{}, query, plan.yaw, plan.start, plan.stop).hit);
  EXPECT_LT(plan.free_headings, query.num_headings);
}

TEST(CollisionWorldTest, ReportsAFruitInsideACageAsBlocked) {
  const Eigen::Vector3d fruit(0, 0, 1.5);
  std::vector<StaticObstacle> cage;
  for (int i = 0; i < 4; ++i) {
    const double a = i * M_PI / 2;
    cage.push_back(StaticObstacle::Box(
        fruit + 0.3 * Eigen::Vector3d(std::cos(a), std::sin(a), 0),
        {0.02 + 0.3 * std::abs(std::sin(a)), 0.02 + 0.3 * std::abs(std::cos(a)), 1}, i));
  }
  const CollisionWorld world(cage);
  ApproachQuery query;
  query.fruit = fruit;
  EXPECT_EQ(world.ChooseApproach(query, VehicleEnvelope{}).status, ApproachStatus::kBlocked);
}

}  // namespace
}  // namespace ffd::controller
