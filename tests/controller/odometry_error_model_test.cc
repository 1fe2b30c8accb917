#include "controller/odometry_error_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ffd::controller {
namespace {

RigidState MovingTruth(double t) {
  RigidState s;
  s.position = {t, 0, 1};
  s.velocity = {1, 0, 0};
  return s;
}

TEST(OdometryErrorModelTest, PerfectModelPassesTruthThrough) {
  OdometryErrorModel model(OdometryErrorParams::Perfect(), 1);
  for (double t = 0; t < 1; t += 0.002) {
    const RigidState est = model.Apply(t, MovingTruth(t));
    EXPECT_LT((est.position - MovingTruth(t).position).norm(), 1e-12);
  }
}

TEST(OdometryErrorModelTest, SameSeedSameEstimates) {
  OdometryErrorModel a(OdometryErrorParams{}, 42), b(OdometryErrorParams{}, 42),
      c(OdometryErrorParams{}, 43);
  double differs = 0;
  for (double t = 0; t < 1; t += 0.002) {
    const RigidState ea = a.Apply(t, MovingTruth(t)), eb = b.Apply(t, MovingTruth(t)),
                     ec = c.Apply(t, MovingTruth(t));
    EXPECT_EQ(ea.position, eb.position);
    differs += (ea.position - ec.position).norm();
  }
  EXPECT_GT(differs, 0);
}

TEST(OdometryErrorModelTest, DelaysByTheLatency) {
  OdometryErrorParams params = OdometryErrorParams::Perfect();
  params.latency = 0.010;
  OdometryErrorModel model(params, 1);
  RigidState est;
  for (int i = 0; i <= 500; ++i) est = model.Apply(i * 0.002, MovingTruth(i * 0.002));
  EXPECT_NEAR(est.position.x(), 1.0 - 0.010, 1e-9);
}

TEST(OdometryErrorModelTest, NoiseHasTheDocumentedSpread) {
  OdometryErrorParams params = OdometryErrorParams::Perfect();
  params.position_noise = 0.003;
  OdometryErrorModel model(params, 9);
  double sum2 = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    sum2 += (model.Apply(i * 0.002, RigidState{}).position).squaredNorm();
  }
  // Sample standard deviation of 3n draws: within 3 % of sigma at this n.
  EXPECT_NEAR(std::sqrt(sum2 / (3 * n)), 0.003, 0.0001);
}

TEST(OdometryErrorModelTest, TrackableShareCountsDepthsInsideTheRange) {
  // 0 is "nothing hit" (sky), 0.3 m is foliage in the downwash, 11 m is beyond parallax.
  EXPECT_DOUBLE_EQ(TrackableShare({0, 0.3f, 0.5f, 2, 10, 11}, 0.5, 10), 0.5);
  EXPECT_DOUBLE_EQ(TrackableShare({}, 0.5, 10), 1.0);
}

TEST(OdometryErrorModelTest, DegradationIsTheSquareRootOfTheLostShareCapped) {
  OdometryErrorParams params;  // nominal share 0.5, cap 4
  OdometryErrorModel model(params, 1);
  EXPECT_DOUBLE_EQ(model.degradation(), 1.0);
  model.SetFeatureShare(0.9);  // more than the nominal share: the nominal figures
  EXPECT_DOUBLE_EQ(model.degradation(), 1.0);
  model.SetFeatureShare(0.5 / 9);
  EXPECT_NEAR(model.degradation(), 3.0, 1e-12);
  model.SetFeatureShare(0);  // foliage fills the view
  EXPECT_DOUBLE_EQ(model.degradation(), 4.0);
  params.foliage_degradation = false;
  OdometryErrorModel off(params, 1);
  off.SetFeatureShare(0);
  EXPECT_DOUBLE_EQ(off.degradation(), 1.0);
}

TEST(OdometryErrorModelTest, ANominalShareGivesTheUndegradedEstimates) {
  OdometryErrorParams params;
  OdometryErrorModel degraded(params, 7);
  params.foliage_degradation = false;
  OdometryErrorModel plain(params, 7);
  degraded.SetFeatureShare(0.6);
  for (double t = 0; t < 1; t += 0.002) {
    EXPECT_EQ(degraded.Apply(t, MovingTruth(t)).position, plain.Apply(t, MovingTruth(t)).position);
  }
}

// A quarter of the nominal features: k = 2, so the white noise's spread doubles and the drift's
// variance after T seconds is k^2 drift_rate^2 T.
TEST(OdometryErrorModelTest, AQuarterOfTheFeaturesDoublesNoiseAndDrift) {
  OdometryErrorParams params = OdometryErrorParams::Perfect();
  params.foliage_degradation = true;
  params.position_noise = 0.003;
  OdometryErrorModel noisy(params, 9);
  noisy.SetFeatureShare(params.nominal_feature_share / 4);
  double sum2 = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) sum2 += noisy.Apply(i * 0.002, RigidState{}).position.squaredNorm();
  EXPECT_NEAR(std::sqrt(sum2 / (3 * n)), 2 * 0.003, 0.0002);

  params.position_noise = 0;
  params.drift_rate = 0.002;
  const int seeds = 400;
  const double duration = 2;
  double drift2 = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    OdometryErrorModel drifting(params, seed);
    drifting.SetFeatureShare(params.nominal_feature_share / 4);
    for (double t = 0; t <= duration + 1e-9; t += 0.002) drifting.Apply(t, RigidState{});
    drift2 += drifting.drift().squaredNorm();
  }
  // 1200 squared Gaussians: the variance estimate is within 12 % (3 standard errors).
  const double expected = 4 * 0.002 * 0.002 * duration;
  EXPECT_NEAR(drift2 / (3 * seeds), expected, 0.12 * expected);
}

}  // namespace
}  // namespace ffd::controller
