// The realistic-sensing models against the figures their headers cite: the D435 depth error
// grows as z^2 sigma_d / (f B), its holes (minimum range, stereo shadow, dark surfaces), the IMU's
// noise density and bias random walk, and the detector's latency and dropped frames.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "eval/effects/calibration_error.h"
#include "eval/effects/detection_latency.h"
#include "eval/effects/imu_model.h"
#include "eval/effects/rotor_model.h"
#include "eval/effects/stereo_depth.h"

namespace ffd::eval {
namespace {

constexpr int kW = 320, kH = 256;
constexpr double kFx = 200;  // px, our camera's focal length

std::vector<float> Wall(double z) { return std::vector<float>(kW * kH, static_cast<float>(z)); }
std::vector<std::uint8_t> Grey(std::uint8_t v) { return std::vector<std::uint8_t>(3 * kW * kH, v); }

StereoDepthParams NoHoles() {
  StereoDepthParams p;
  p.edge_hole_p = p.dark_hole_p = p.saturated_hole_p = 0;
  return p;
}

TEST(StereoDepthTest, ErrorGrowsWithTheSquareOfRange) {
  const StereoDepthParams p = NoHoles();
  for (double z : {0.8, 1.4, 2.5}) {
    double sum = 0, sum2 = 0;
    int n = 0;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const auto out = ApplyStereoDepth(Wall(z), Grey(128), kW, kH, kFx, p, seed);
      for (float m : out) {
        ASSERT_GT(m, 0.0f);
        sum += m - z;
        sum2 += (m - z) * (m - z);
        ++n;
      }
    }
    const double sigma = StereoDepthSigma(p, z);
    const double rms = std::sqrt(sum2 / n);
    EXPECT_NEAR(rms, sigma, 0.12 * sigma) << "z " << z;
    EXPECT_LT(std::abs(sum / n), 0.15 * sigma) << "z " << z;
  }
  // Intel's formula at 2 m with 0.08 px: 2000^2 * 0.08 / (446.8 * 50) = 14.3 mm.
  StereoDepthParams intel = p;
  intel.subpixel_rms = 0.08;
  EXPECT_NEAR(StereoDepthSigma(intel, 2.0), 0.0143, 0.0002);
}

TEST(StereoDepthTest, QuantisesToTheDepthUnit) {
  const auto out = ApplyStereoDepth(Wall(1.0), Grey(128), kW, kH, kFx, NoHoles(), 3);
  for (float m : out) EXPECT_NEAR(std::round(m * 1000.0) / 1000.0, m, 1e-6);
}

TEST(StereoDepthTest, NothingBelowTheMinimumRange) {
  const auto out = ApplyStereoDepth(Wall(0.15), Grey(128), kW, kH, kFx, NoHoles(), 1);
  for (float m : out) EXPECT_EQ(m, 0.0f);
}

TEST(StereoDepthTest, ShadowLeftOfANearObjectHasTheStereoWidth) {
  // Background at 2 m, a near object at 0.6 m on the right half: the band left of its edge that
  // the right imager cannot see is f B (1/0.6 - 1/2) = 11.7 px wide.
  std::vector<float> depth = Wall(2.0);
  for (int y = 0; y < kH; ++y)
    for (int x = kW / 2; x < kW; ++x) depth[y * kW + x] = 0.6f;
  const StereoDepthParams p = NoHoles();
  const auto out = ApplyStereoDepth(depth, Grey(128), kW, kH, kFx, p, 5);
  const double width = StereoShadowWidth(p, kFx, 0.6, 2.0);
  ASSERT_NEAR(width, 11.67, 0.01);
  for (int y = 0; y < kH; y += 17) {
    int holes = 0;
    for (int x = 0; x < kW / 2; ++x) holes += out[y * kW + x] == 0.0f;
    EXPECT_NEAR(holes, width, 1.0) << "row " << y;
    for (int x = 0; x < kW / 2 - 13; ++x) EXPECT_GT(out[y * kW + x], 0.0f);  // only the band
    for (int x = kW / 2; x < kW; ++x) EXPECT_GT(out[y * kW + x], 0.0f);      // the object itself
  }
}

TEST(StereoDepthTest, DarkAndEdgePixelsLoseDepthAtTheirRates) {
  StereoDepthParams p = NoHoles();
  p.dark_hole_p = 0.6;
  const auto dark = ApplyStereoDepth(Wall(1.0), Grey(5), kW, kH, kFx, p, 2);
  int holes = 0;
  for (float m : dark) holes += m == 0.0f;
  EXPECT_NEAR(holes / double(kW * kH), 0.6, 0.01);
  // A bright grey surface keeps all of its depth.
  const auto grey = ApplyStereoDepth(Wall(1.0), Grey(128), kW, kH, kFx, p, 2);
  for (float m : grey) EXPECT_GT(m, 0.0f);
  // Edges: a horizontal step (no shadow across rows), half of its edge pixels fail.
  p = NoHoles();
  p.edge_hole_p = 0.5;
  std::vector<float> step = Wall(1.0);
  for (int y = kH / 2; y < kH; ++y)
    for (int x = 0; x < kW; ++x) step[y * kW + x] = 1.5f;
  const auto out = ApplyStereoDepth(step, Grey(128), kW, kH, kFx, p, 9);
  int edge_holes = 0;
  for (int x = 0; x < kW; ++x)
    edge_holes += (out[(kH / 2 - 1) * kW + x] == 0.0f) + (out[(kH / 2) * kW + x] == 0.0f);
  EXPECT_NEAR(edge_holes / (2.0 * kW), 0.5, 0.07);
  for (int x = 0; x < kW; ++x) EXPECT_GT(out[10 * kW + x], 0.0f);
}

TEST(StereoDepthTest, DeterministicIdealAndChecked) {
  std::vector<float> depth = Wall(1.2);
  depth[7] = 0;  // no hit stays no hit
  const StereoDepthParams p;
  EXPECT_EQ(ApplyStereoDepth(depth, Grey(90), kW, kH, kFx, p, 4),
            ApplyStereoDepth(depth, Grey(90), kW, kH, kFx, p, 4));
  EXPECT_NE(ApplyStereoDepth(depth, Grey(90), kW, kH, kFx, p, 4),
            ApplyStereoDepth(depth, Grey(90), kW, kH, kFx, p, 5));
  EXPECT_EQ(ApplyStereoDepth(depth, Grey(90), kW, kH, kFx, p, 4)[7], 0.0f);
  StereoDepthParams ideal;
  ideal.ideal = true;
  EXPECT_EQ(ApplyStereoDepth(depth, {}, kW, kH, kFx, ideal, 4), depth);
  StereoDepthParams bad;
  bad.baseline = std::nan("");
  EXPECT_THROW(ApplyStereoDepth(depth, {}, kW, kH, kFx, bad, 1), std::invalid_argument);
  EXPECT_THROW(ApplyStereoDepth(depth, {}, kW + 1, kH, kFx, p, 1), std::invalid_argument);
}

ImuErrorParams Only(double gyro_density, double accel_walk, double vibration) {
  ImuErrorParams p;
  p.gyro_noise_density = gyro_density;
  p.gyro_bias_sigma = p.gyro_bias_walk = p.accel_bias_sigma = 0;
  p.accel_noise_density = 0;
  p.accel_bias_walk = accel_walk;
  p.vibration_gyro = 0;
  p.vibration_accel = vibration;
  return p;
}

TEST(ImuErrorModelTest, WhiteNoiseFollowsTheDensityAndRate) {
  const ImuErrorParams p = Only(2.44e-4, 0, 0);
  for (double dt : {0.002, 0.005}) {
    ImuErrorModel imu(p, 7);
    double sum2 = 0;
    const int n = 20000;
    for (int k = 1; k <= n; ++k) sum2 += imu.Apply(k * dt, {}).gyro.squaredNorm();
    EXPECT_NEAR(std::sqrt(sum2 / (3 * n)), 2.44e-4 / std::sqrt(dt), 0.03 * 2.44e-4 / std::sqrt(dt));
  }
}

TEST(ImuErrorModelTest, BiasWalksAsSqrtTime) {
  const ImuErrorParams p = Only(0, 3e-3, 0);
  const double dt = 0.002, t_end = 10.0;
  double sum2 = 0;
  const int runs = 300;
  for (int s = 0; s < runs; ++s) {
    ImuErrorModel imu(p, 100 + s);
    ImuReading r;
    for (int k = 1; k * dt <= t_end + 1e-9; ++k) r = imu.Apply(k * dt, {});
    sum2 += r.accel.squaredNorm();
  }
  const double expected = 3e-3 * std::sqrt(t_end);
  EXPECT_NEAR(std::sqrt(sum2 / (3 * runs)), expected, 0.1 * expected);
}

TEST(ImuErrorModelTest, VibrationHasItsAmplitudeAndIdealPassesThrough) {
  ImuErrorModel imu(Only(0, 0, 2.0), 3);
  double sum2 = 0;
  const int n = 10000;
  for (int k = 1; k <= n; ++k) sum2 += imu.Apply(k * 0.0013, {}).accel.squaredNorm();
  EXPECT_NEAR(std::sqrt(sum2 / (3 * n)), 2.0 / std::sqrt(2.0), 0.03);
  ImuErrorParams ideal;
  ideal.ideal = true;
  ImuErrorModel exact(ideal, 3);
  ImuReading truth;
  truth.gyro = {0.1, -0.2, 0.3};
  EXPECT_EQ(exact.Apply(0.002, truth).gyro, truth.gyro);
  ImuErrorModel a(ImuErrorParams{}, 11), b(ImuErrorParams{}, 11);
  EXPECT_EQ(a.Apply(0.002, truth).accel, b.Apply(0.002, truth).accel);
  EXPECT_THROW(a.Apply(0.002, truth), std::invalid_argument);  // time must move on
}

TEST(DetectionLatencyTest, ResultsArriveAfterTransferAndInference) {
  DetectionLatencyParams p;
  p.jitter = 0;
  DetectionLatency<int> lat(p, 1);
  const double frame = 1.0 / 30;
  for (int k = 0; k < 30; ++k) {
    const double t = k * frame;
    ASSERT_TRUE(lat.Accepts(t));
    lat.Push(t, k);
    double capture = -1;
    int result = -1;
    EXPECT_FALSE(lat.Pop(t + 0.0139, &capture, &result));
    ASSERT_TRUE(lat.Pop(t + 0.0141, &capture, &result));
    EXPECT_EQ(result, k);
    EXPECT_DOUBLE_EQ(capture, t);
  }
  EXPECT_EQ(lat.dropped(), 0);
  EXPECT_NEAR(lat.mean_latency(), 0.014, 1e-9);
}

TEST(DetectionLatencyTest, ASlowDetectorDropsFramesAndIdealHasNoDelay) {
  DetectionLatencyParams p;
  p.jitter = 0;
  p.inference = 0.050;  // slower than the 30 Hz camera: every other frame is dropped
  DetectionLatency<int> lat(p, 1);
  for (int k = 0; k < 60; ++k) {
    const double t = k / 30.0;
    if (lat.Accepts(t)) lat.Push(t, k);
  }
  EXPECT_EQ(lat.processed(), 30);
  EXPECT_EQ(lat.dropped(), 30);
  DetectionLatencyParams ideal;
  ideal.ideal = true;
  DetectionLatency<int> now(ideal, 1);
  now.Push(0.5, 4);
  double capture = 0;
  int r = 0;
  EXPECT_TRUE(now.Pop(0.5, &capture, &r));
  p.transfer = -1;
  EXPECT_THROW(DetectionLatency<int>(p, 1), std::invalid_argument);
}

TEST(CalibrationErrorTest, BeliefsSpreadByTheirSigmasAndIdealIsTheTruth) {
  Eigen::Matrix3d K;
  K << 200, 0, 160, 0, 200, 128, 0, 0, 1;
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  mount.translation() = Eigen::Vector3d(0.1, 0, -0.05);
  const CalibrationErrorParams p;
  double focal2 = 0, cx2 = 0, angle2 = 0, offset2 = 0;
  const int n = 2000;
  for (int s = 0; s < n; ++s) {
    const CameraBelief b = DrawCameraBelief(p, K, mount, s);
    focal2 += std::pow(b.K(0, 0) / 200 - 1, 2);
    EXPECT_DOUBLE_EQ(b.K(0, 0) / K(0, 0), b.K(1, 1) / K(1, 1));
    cx2 += std::pow(b.K(0, 2) - 160, 2);
    angle2 += Eigen::AngleAxisd(mount.linear().transpose() * b.T_body_camera.linear()).angle() *
              Eigen::AngleAxisd(mount.linear().transpose() * b.T_body_camera.linear()).angle();
    offset2 += (b.T_body_camera.translation() - mount.translation()).squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(focal2 / n), p.focal_rel_sigma, 0.05 * p.focal_rel_sigma);
  EXPECT_NEAR(std::sqrt(cx2 / n), p.principal_px_sigma, 0.05 * p.principal_px_sigma);
  // The rotation angle of three independent axis errors: its RMS is sqrt(3) sigma.
  EXPECT_NEAR(std::sqrt(angle2 / n), std::sqrt(3.0) * p.mount_angle_sigma,
              0.05 * p.mount_angle_sigma * 1.73);
  EXPECT_NEAR(std::sqrt(offset2 / n), std::sqrt(3.0) * p.mount_offset_sigma,
              0.05 * p.mount_offset_sigma * 1.73);
  CalibrationErrorParams ideal;
  ideal.ideal = true;
  const CameraBelief exact = DrawCameraBelief(ideal, K, mount, 3);
  EXPECT_EQ(exact.K, K);
  EXPECT_TRUE(exact.T_body_camera.isApprox(mount, 0));
}

TEST(RotorModelTest, RotorsDifferAndTheBatterySagsUnderLoad) {
  RotorModelParams p;
  double spread2 = 0;
  const int n = 500;
  for (int s = 0; s < n; ++s) {
    const RotorModel model(p, s);
    for (double v : model.spread()) spread2 += (v - 1) * (v - 1);
  }
  EXPECT_NEAR(std::sqrt(spread2 / (4 * n)), p.thrust_spread, 0.1 * p.thrust_spread);

  p.thrust_spread = 0;
  RotorModel rotors(p, 1);
  const std::array<double, 4> hover = {6.0, 6.0, 6.0, 6.0};  // 24 N: 240 W at 0.1 N/W
  const std::array<double, 4> first = rotors.Deliver(hover, 0.002);
  EXPECT_NEAR(first[0], 6.0, 1e-9) << "the ESCs are calibrated at the first load";
  const double v0 = rotors.voltage();
  EXPECT_LT(v0, 4 * (3.5 + 0.7 * 0.9)) << "under load the pack sits below its open circuit";
  std::array<double, 4> out{};
  for (int k = 0; k < 60000; ++k) out = rotors.Deliver(hover, 0.002);  // two minutes
  // About 240 W / 16 V = 15 A for 120 s: 0.5 A h of 5, 10 % of the charge.
  EXPECT_NEAR(0.9 - rotors.charge(), 240.0 / 16.0 * 120 / 3600 / 5, 0.01);
  EXPECT_LT(out[0], 6.0);
  EXPECT_NEAR(out[0] / 6.0, std::pow(rotors.voltage() / v0, 2), 1e-9);
  RotorModelParams ideal;
  ideal.ideal = true;
  EXPECT_EQ(RotorModel(ideal, 1).Deliver(hover, 0.002), hover);
  p.cells = 0;
  EXPECT_THROW(RotorModel(p, 1), std::invalid_argument);
}

}  // namespace
}  // namespace ffd::eval
