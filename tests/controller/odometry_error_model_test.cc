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

}  // namespace
}  // namespace ffd::controller
