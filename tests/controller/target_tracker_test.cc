#include "controller/target_tracker.h"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include <random>

namespace ffd::controller {
namespace {

std::vector<TargetMeasurement> Noisy(const std::vector<Eigen::Vector3d>& fruit, std::mt19937* rng) {
  std::normal_distribution<double> n(0, 0.01);
  std::vector<TargetMeasurement> out;
  for (const auto& p : fruit)
    out.push_back({p + Eigen::Vector3d(n(*rng), n(*rng), n(*rng)), 1.0, 0.9});
  return out;
}

TEST(TargetTrackerTest, KeepsIdentitiesThroughAMissedFrame) {
  const std::vector<Eigen::Vector3d> fruit = {{1, 0, 1.5}, {1.08, 0.02, 1.45}, {1.5, 0.3, 1.2}};
  TargetTracker tracker;
  std::mt19937 rng(1);
  double t = 0;
  for (int frame = 0; frame < 5; ++frame, t += 1.0 / 30) tracker.Update(t, Noisy(fruit, &rng));
  ASSERT_EQ(tracker.Confirmed().size(), 3u);
  std::vector<int> ids;
  for (const auto& p : fruit) {
    for (const Track& track : tracker.tracks()) {
      if ((track.position - p).norm() < 0.03) ids.push_back(track.id);
    }
  }
  ASSERT_EQ(ids.size(), 3u);
  // Frame 5: the detector misses everything; frame 6: it misses the middle fruit and lists the
  // others in a different order.
  tracker.Update(t, {});
  t += 1.0 / 30;
  std::vector<TargetMeasurement> partial = Noisy({fruit[2], fruit[0]}, &rng);
  tracker.Update(t, partial);
  t += 1.0 / 30;
  for (int frame = 0; frame < 3; ++frame, t += 1.0 / 30) tracker.Update(t, Noisy(fruit, &rng));
  ASSERT_EQ(tracker.tracks().size(), 3u) << "no duplicate tracks";
  for (int i = 0; i < 3; ++i) {
    const Track* track = tracker.Find(ids[i]);
    ASSERT_NE(track, nullptr) << "fruit " << i << " lost its identity";
    EXPECT_LT((track->position - fruit[i]).norm(), 0.02);
    EXPECT_TRUE(track->confirmed);
  }
}

TEST(TargetTrackerTest, DropsAOneFrameFalsePositiveWithoutConfirmingIt) {
  TargetTracker tracker;
  tracker.Update(0.0, {{{1, 0, 1}, 1, 0.9}});
  tracker.Update(0.033, {{{1, 0, 1}, 1, 0.9}, {{2, 1, 1}, 2, 0.4}});  // a spurious box
  tracker.Update(0.066, {{{1, 0, 1}, 1, 0.9}});
  tracker.Update(0.100, {{{1, 0, 1}, 1, 0.9}});
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].id, 0);
  EXPECT_TRUE(tracker.tracks()[0].confirmed);
}

TEST(TargetTrackerTest, DeletesATrackAfterTooManyMisses) {
  TrackerParams params;
  params.max_misses_confirmed = 3;
  TargetTracker tracker(params);
  for (int i = 0; i < 4; ++i) tracker.Update(i * 0.033, {{{1, 0, 1}, 1, 0.9}});
  for (int i = 4; i < 7; ++i) tracker.Update(i * 0.033, {});
  EXPECT_EQ(tracker.tracks().size(), 1u) << "three misses are tolerated";
  tracker.Update(7 * 0.033, {});
  EXPECT_TRUE(tracker.tracks().empty());
}

TEST(TargetTrackerTest, FilterAveragesNoiseDown) {
  TargetTracker tracker;
  std::mt19937 rng(4);
  const Eigen::Vector3d fruit(0.5, 0.5, 1);
  for (int i = 0; i < 60; ++i) tracker.Update(i / 30.0, Noisy({fruit}, &rng));
  ASSERT_EQ(tracker.tracks().size(), 1u);
  // 60 measurements of 1 cm noise: the estimate is well under the single-shot error.
  EXPECT_LT((tracker.tracks()[0].position - fruit).norm(), 0.006);
}

// A box without a usable depth still sees its track: the ray moves the track across it (not along
// it), resets its misses, and never starts a track of its own.
TEST(TargetTrackerTest, BearingsKeepATrackSeenAndPullItOntoTheRay) {
  TrackerParams params;
  params.max_misses_confirmed = 3;
  TargetTracker tracker(params);
  for (int i = 0; i < 4; ++i) tracker.Update(i * 0.033, {{{1.5, 0.03, 1}, 1.5, 0.9}});
  ASSERT_EQ(tracker.tracks().size(), 1u);
  const int id = tracker.tracks()[0].id;
  // The camera at the origin sees the fruit at (1.5, 0, 1): 3 cm across the ray from the track.
  BearingMeasurement ray;
  ray.direction = Eigen::Vector3d(1.5, 0, 1).normalized();
  ray.score = 0.8;
  const BearingMeasurement elsewhere{{0, 0, 0}, Eigen::Vector3d(1, 1, 0).normalized(), 0.9};
  std::vector<int> fed;
  for (int i = 4; i < 20; ++i) {
    fed = tracker.UpdateFrame(i * 0.033, {{}, {ray, elsewhere}, nullptr}).bearings;
    ASSERT_EQ(fed.size(), 2u);
    EXPECT_EQ(fed[0], id);
    EXPECT_EQ(fed[1], -1) << "a ray far from every track feeds none";
  }
  ASSERT_EQ(tracker.tracks().size(), 1u) << "16 frames of bearings alone: seen, not missed";
  const Track& track = tracker.tracks()[0];
  EXPECT_EQ(track.misses, 0);
  EXPECT_EQ(track.hits, 4) << "hits count 3-D measurements only";
  const double range = track.position.dot(ray.direction);
  const double across = (track.position - range * ray.direction).norm();
  EXPECT_LT(across, 0.01) << "pulled onto the ray";
  EXPECT_NEAR(range, Eigen::Vector3d(1.5, 0.03, 1).dot(ray.direction), 0.005) << "range kept";
  // A box whose size puts its fruit at 3.5 m is not of the track 1.8 m away.
  BearingMeasurement far = ray;
  far.range = 3.5;
  EXPECT_EQ(tracker.UpdateFrame(0.7, {{}, {far}, nullptr}).bearings[0], -1);
  far.range = 2.0;
  EXPECT_EQ(tracker.UpdateFrame(0.733, {{}, {far}, nullptr}).bearings[0], id) << "within 40 %";
}

// A bearing moves a track across its ray only, by no more than the ray passes from it, from any
// direction. The old 3-D update, with a 1 km variance along the ray, inverted a matrix of condition
// 1e9 (its determinant cancelled from products of 1e18) and once moved a track 17 m (orchard seed
// 698206, 4.27 s).
TEST(TargetTrackerTest, ABearingMovesATrackOnlyAcrossItsRay) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0, 1);
  const Eigen::Vector3d fruit(-1.53, 1.16, 1.62);
  for (int k = 0; k < 500; ++k) {
    TargetTracker tracker;
    for (int i = 0; i < 6; ++i) tracker.Update(i * 0.033, Noisy({fruit}, &rng));
    const Eigen::Vector3d start = tracker.tracks()[0].position;
    const Eigen::Vector3d d = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    BearingMeasurement b;
    b.origin = start - 0.74 * d + 0.02 * d.unitOrthogonal();  // 2 cm off the track
    b.direction = d;
    const std::vector<int> fed = tracker.UpdateFrame(0.2, {{}, {b}, nullptr}).bearings;
    ASSERT_GE(fed[0], 0) << "ray " << k;
    const Track& track = tracker.tracks()[0];
    const Eigen::Vector3d moved = track.position - start;
    ASSERT_LT(moved.norm(), 0.021) << "ray " << k;
    ASSERT_LT(std::abs(moved.dot(d)), 1e-4) << "ray " << k << ": the range is kept";
    ASSERT_GT(
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(track.covariance).eigenvalues().minCoeff(),
        0)
        << "ray " << k;
  }
}

// Frames in which the fruit could not have been seen (out of view, hidden) are no misses.
TEST(TargetTrackerTest, AFruitOutOfSightIsNotMissed) {
  TrackerParams params;
  params.max_misses_confirmed = 3;
  TargetTracker tracker(params);
  for (int i = 0; i < 4; ++i) tracker.Update(i * 0.033, {{{1, 0, 1}, 1, 0.9}});
  TrackerFrame out_of_sight;
  out_of_sight.visible = [](const Eigen::Vector3d&) { return false; };
  for (int i = 4; i < 40; ++i) tracker.UpdateFrame(i * 0.033, out_of_sight);
  ASSERT_EQ(tracker.tracks().size(), 1u) << "36 frames out of sight";
  EXPECT_EQ(tracker.tracks()[0].misses, 0);
  TrackerFrame in_sight;
  in_sight.visible = [](const Eigen::Vector3d&) { return true; };
  for (int i = 40; i < 44; ++i) tracker.UpdateFrame(i * 0.033, in_sight);
  EXPECT_TRUE(tracker.tracks().empty()) << "four frames in sight without it";
}

}  // namespace
}  // namespace ffd::controller
