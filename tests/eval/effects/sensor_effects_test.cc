#include "eval/effects/sensor_effects.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace ffd::eval {
namespace {

cv::Mat Flat(int value, int size = 128) {
  return cv::Mat(size, size, CV_8UC3, cv::Scalar(value, value, value));
}

void MeanStd(const cv::Mat& img, double* mean, double* stddev) {
  cv::Scalar m, s;
  cv::meanStdDev(img.reshape(1), m, s);
  *mean = m[0];
  *stddev = s[0];
}

const CameraMotion kStill;
const Intrinsics kK{300, 300};

TEST(SensorEffectsTest, NoEffectsIsTheIdentity) {
  cv::Mat img = Flat(90);
  img.at<cv::Vec3b>(3, 4) = {1, 2, 3};
  const cv::Mat out = ApplySensorEffects(img, {}, kStill, kK, 1);
  EXPECT_EQ(cv::norm(img, out, cv::NORM_INF), 0);
}

TEST(SensorEffectsTest, GaussianNoiseHasTheRequestedStandardDeviation) {
  SensorEffectParams p;
  p.gaussian_noise = 6;
  double mean, stddev;
  MeanStd(ApplySensorEffects(Flat(128), p, kStill, kK, 3), &mean, &stddev);
  // 49k samples: the standard error of the std is ~0.02 DN; rounding adds 1/12 DN^2 of variance.
  EXPECT_NEAR(mean, 128, 0.1);
  EXPECT_NEAR(stddev, std::sqrt(36 + 1.0 / 12), 0.1);
}

TEST(SensorEffectsTest, ShotNoiseVarianceGrowsWithSignal) {
  SensorEffectParams p;
  p.shot_noise_full_well = 1000;  // electrons at 255
  double mean_dark, std_dark, mean_bright, std_bright;
  MeanStd(ApplySensorEffects(Flat(40), p, kStill, kK, 5), &mean_dark, &std_dark);
  MeanStd(ApplySensorEffects(Flat(200), p, kStill, kK, 5), &mean_bright, &std_bright);
  // Poisson: variance in DN^2 = value * 255 / full_well (+ 1/12 from rounding).
  EXPECT_NEAR(std_dark, std::sqrt(40 * 0.255 + 1.0 / 12), 0.1);
  EXPECT_NEAR(std_bright, std::sqrt(200 * 0.255 + 1.0 / 12), 0.15);
  EXPECT_NEAR(mean_bright, 200, 0.2);
}

TEST(SensorEffectsTest, SameSeedSameBytesOtherSeedOtherBytes) {
  SensorEffectParams p;
  p.gaussian_noise = 4;
  p.shot_noise_full_well = 5000;
  const cv::Mat a = ApplySensorEffects(Flat(100), p, kStill, kK, 11);
  const cv::Mat b = ApplySensorEffects(Flat(100), p, kStill, kK, 11);
  const cv::Mat c = ApplySensorEffects(Flat(100), p, kStill, kK, 12);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0);
}

TEST(SensorEffectsTest, ExposureScalesLinearLight) {
  SensorEffectParams p;
  p.exposure_ev = 1;  // twice the light: 128 -> 255 * (2 (128/255)^2.2)^(1/2.2)
  const cv::Mat out = ApplySensorEffects(Flat(128), p, kStill, kK, 0);
  EXPECT_NEAR(out.at<cv::Vec3b>(0, 0)[0], 128 * std::pow(2.0, 1 / 2.2), 0.6);
  p.exposure_ev = -4;  // 255 * ((128/255)^2.2 / 16)^(1/2.2) = 36.3
  EXPECT_EQ(ApplySensorEffects(Flat(128), p, kStill, kK, 0).at<cv::Vec3b>(0, 0)[0], 36);
  p.exposure_ev = 4;  // saturates
  EXPECT_EQ(ApplySensorEffects(Flat(128), p, kStill, kK, 0).at<cv::Vec3b>(0, 0)[0], 255);
}

TEST(SensorEffectsTest, LowerJpegQualityLosesMore) {
  cv::Mat img(96, 96, CV_8UC3);
  cv::randu(img, 0, 255);
  cv::GaussianBlur(img, img, {0, 0}, 1.5);  // foliage-like texture: fine detail JPEG drops first
  SensorEffectParams p;
  p.jpeg_quality = 95;
  const double err_high = cv::norm(img, ApplySensorEffects(img, p, kStill, kK, 0), cv::NORM_L2);
  p.jpeg_quality = 10;
  const double err_low = cv::norm(img, ApplySensorEffects(img, p, kStill, kK, 0), cv::NORM_L2);
  EXPECT_GT(err_high, 0);
  EXPECT_GT(err_low, 1.5 * err_high);
}

// Width of the bright region of a blurred dot along a row and a column through its centre.
void Spread(const cv::Mat& img, int* along_x, int* along_y) {
  *along_x = *along_y = 0;
  for (int i = 0; i < img.cols; ++i) *along_x += img.at<cv::Vec3b>(img.rows / 2, i)[0] > 0;
  for (int i = 0; i < img.rows; ++i) *along_y += img.at<cv::Vec3b>(i, img.cols / 2)[0] > 0;
}

TEST(SensorEffectsTest, MotionBlurFollowsTheImageMotion) {
  cv::Mat dot = Flat(0, 65);
  dot.at<cv::Vec3b>(32, 32) = {255, 255, 255};
  SensorEffectParams p;
  p.motion_blur = true;
  p.shutter_fraction = 1;
  CameraMotion yaw;  // rotation about the camera's y axis moves the image along x
  yaw.angular_velocity = {0, 1.0, 0};
  yaw.frame_interval = 0.05;  // 300 px/rad * 1 rad/s * 0.05 s = 15 px
  int sx, sy;
  Spread(ApplySensorEffects(dot, p, yaw, kK, 0), &sx, &sy);
  EXPECT_GE(sx, 14);
  EXPECT_LE(sy, 2);
  CameraMotion pitch;
  pitch.angular_velocity = {1.0, 0, 0};
  pitch.frame_interval = 0.05;
  Spread(ApplySensorEffects(dot, p, pitch, kK, 0), &sx, &sy);
  EXPECT_LE(sx, 2);
  EXPECT_GE(sy, 14);
  // Sideways flight at 1 m/s past a scene 1.5 m away: 300 * 1 / 1.5 * 0.05 = 10 px along x.
  const auto v = BlurVector({{0, 0, 0}, {1, 0, 0}, 0.05}, kK, 0.05, 1.5);
  EXPECT_NEAR(v[0], -10, 1e-9);
  EXPECT_NEAR(v[1], 0, 1e-12);
}

TEST(SensorEffectsTest, LineKernelSumsToOne) {
  for (const auto& b : std::vector<std::array<double, 2>>{{0, 0}, {3, 4}, {-7.3, 2.1}}) {
    const cv::Mat k = LineKernel(b);
    EXPECT_NEAR(cv::sum(k)[0], 1.0, 1e-5);
    EXPECT_EQ(k.rows % 2, 1);
  }
}

TEST(SensorEffectsTest, RejectsOtherImageTypes) {
  SensorEffectParams p;
  EXPECT_THROW(ApplySensorEffects(cv::Mat(4, 4, CV_8UC1), p, kStill, kK, 0), std::invalid_argument);
}

TEST(CameraLookTest, IdealCameraIsThePerturbationsAlone) {
  cv::Mat img(40, 50, CV_8UC3);
  cv::randu(img, 0, 255);
  SensorEffectParams p;
  p.ideal = true;
  p.gaussian_noise = 2;
  EXPECT_EQ(cv::norm(ApplyCamera(img, p, kStill, kK, 3), ApplySensorEffects(img, p, kStill, kK, 3),
                     cv::NORM_INF),
            0);
  p.ideal = false;
  EXPECT_GT(cv::norm(ApplyCamera(img, p, kStill, kK, 3), ApplySensorEffects(img, p, kStill, kK, 3),
                     cv::NORM_L1),
            0);
}

TEST(CameraLookTest, VignettingDarkensTheCornersAndExposureBrightens) {
  CameraLook look;
  look.full_well = 0;
  look.read_noise = 0;
  look.jpeg_quality = 0;
  look.blur_sigma = 0;
  look.saturation = 1;
  look.vignetting = 0.5;
  look.exposure_ev = 0;
  const cv::Mat out = ApplyCameraLook(Flat(128, 65), look, kStill, kK, 0);
  const int centre = out.at<cv::Vec3b>(32, 32)[1], corner = out.at<cv::Vec3b>(0, 0)[1];
  EXPECT_NEAR(centre, 128, 3);  // contrast's S-curve keeps mid-grey
  // Half the light at the corner: 255 * (0.5 (128/255)^2.2)^(1/2.2) = 93.5 before the S-curve.
  EXPECT_LT(corner, 100);
  EXPECT_GT(corner, 75);
  look.vignetting = 0;
  look.exposure_ev = 1;
  EXPECT_GT(ApplyCameraLook(Flat(128, 65), look, kStill, kK, 0).at<cv::Vec3b>(0, 0)[1], 160);
}

TEST(CameraLookTest, SameSeedSameFrameAndRandomLooksAreSeeded) {
  cv::Mat img(40, 50, CV_8UC3);
  cv::randu(img, 0, 255);
  const CameraLook look;
  EXPECT_EQ(cv::norm(ApplyCameraLook(img, look, kStill, kK, 9),
                     ApplyCameraLook(img, look, kStill, kK, 9), cv::NORM_INF),
            0);
  EXPECT_GT(cv::norm(ApplyCameraLook(img, look, kStill, kK, 9),
                     ApplyCameraLook(img, look, kStill, kK, 10), cv::NORM_L1),
            0);
  CameraMotion m1, m2;
  const CameraLook a = RandomCameraLook(look, 5, &m1), b = RandomCameraLook(look, 5, &m2);
  EXPECT_EQ(a.exposure_ev, b.exposure_ev);
  EXPECT_EQ(a.jpeg_quality, b.jpeg_quality);
  EXPECT_EQ(m1.angular_velocity, m2.angular_velocity);
  EXPECT_NE(a.exposure_ev, RandomCameraLook(look, 6, nullptr).exposure_ev);
  EXPECT_GE(a.jpeg_quality, 55);
  EXPECT_LE(a.jpeg_quality, 97);
}

}  // namespace
}  // namespace ffd::eval
