#include "controller/trajectory.h"

#include <gtest/gtest.h>

namespace ffd::controller {
namespace {

TEST(MinimumJerkSegmentTest, StartsAndEndsAtRestOnTheWaypoints) {
  const Eigen::Vector3d a(0, 0, 1), b(2, -1, 1.5);
  const MinimumJerkSegment seg(a, 0.0, b, 1.0, 10.0, TrajectoryLimits{});
  const FlatSetpoint start = seg.Sample(10.0), end = seg.Sample(seg.end_time());
  EXPECT_LT((start.position - a).norm(), 1e-12);
  EXPECT_LT((end.position - b).norm(), 1e-12);
  EXPECT_LT(start.velocity.norm() + end.velocity.norm(), 1e-12);
  EXPECT_LT(start.acceleration.norm() + end.acceleration.norm(), 1e-9);
  EXPECT_NEAR(end.yaw, 1.0, 1e-12);
  EXPECT_LT((seg.Sample(1e9).position - b).norm(), 1e-12) << "held after the end";
}

TEST(MinimumJerkSegmentTest, RespectsSpeedAndAccelerationLimits) {
  TrajectoryLimits limits;
  limits.max_speed = 0.5;
  limits.max_acceleration = 0.8;
  const MinimumJerkSegment seg({0, 0, 0}, 0, {3, 0, 0}, 0, 0, limits);
  double peak_v = 0, peak_a = 0;
  for (double t = 0; t <= seg.duration(); t += 0.001) {
    const FlatSetpoint s = seg.Sample(t);
    peak_v = std::max(peak_v, s.velocity.norm());
    peak_a = std::max(peak_a, s.acceleration.norm());
  }
  EXPECT_LE(peak_v, limits.max_speed * 1.001);
  EXPECT_LE(peak_a, limits.max_acceleration * 1.001);
  EXPECT_GT(peak_v, limits.max_speed * 0.95) << "as fast as allowed";
}

TEST(MinimumJerkSegmentTest, VelocityIsTheDerivativeOfPosition) {
  const MinimumJerkSegment seg({0, 0, 0}, 0, {1, 2, 0.5}, -2.0, 0, TrajectoryLimits{});
  const double h = 1e-6;
  for (double t = 0.1; t < seg.duration(); t += 0.3) {
    const FlatSetpoint s = seg.Sample(t);
    const Eigen::Vector3d dp = (seg.Sample(t + h).position - seg.Sample(t - h).position) / (2 * h);
    const Eigen::Vector3d dv = (seg.Sample(t + h).velocity - seg.Sample(t - h).velocity) / (2 * h);
    EXPECT_LT((dp - s.velocity).norm(), 1e-6);
    EXPECT_LT((dv - s.acceleration).norm(), 1e-5);
  }
}

TEST(MinimumJerkSegmentTest, LeavesWithTheGivenVelocityAndEndsAtRest) {
  const Eigen::Vector3d a(0, 0, 1), b(-1, 0, 1), v0(-0.4, 0.1, 0);
  const MinimumJerkSegment seg(a, v0, 0.0, b, 0.0, 0.0, TrajectoryLimits{});
  EXPECT_LT((seg.Sample(0).velocity - v0).norm(), 1e-12);
  EXPECT_LT(seg.Sample(0).acceleration.norm(), 1e-12);
  EXPECT_LT((seg.Sample(0).position - a).norm(), 1e-12);
  const FlatSetpoint end = seg.Sample(seg.end_time());
  EXPECT_LT((end.position - b).norm(), 1e-12);
  EXPECT_LT(end.velocity.norm() + end.acceleration.norm(), 1e-9);
  const double h = 1e-6;
  for (double t = 0.1; t < seg.duration(); t += 0.3) {
    const Eigen::Vector3d dp = (seg.Sample(t + h).position - seg.Sample(t - h).position) / (2 * h);
    const Eigen::Vector3d dv = (seg.Sample(t + h).velocity - seg.Sample(t - h).velocity) / (2 * h);
    EXPECT_LT((dp - seg.Sample(t).velocity).norm(), 1e-6);
    EXPECT_LT((dv - seg.Sample(t).acceleration).norm(), 1e-5);
  }
}

}  // namespace
}  // namespace ffd::controller
