// Camera effects applied to a rendered RGB frame before the detector sees it: exposure, motion
// blur from the vehicle's motion, shot and Gaussian noise, JPEG compression, in that order (the
// order light meets a real sensor and its encoder). Seeded and deterministic: the same frame,
// parameters, motion and seed give the same bytes on every standard library (scenes::Rng).
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>

namespace ffd::eval {

struct SensorEffectParams {
  double exposure_ev = 0;           // EV stops, scales linear intensity by 2^ev (sRGB gamma 2.2)
  double gaussian_noise = 0;        // DN (0..255 scale), standard deviation of read noise
  double shot_noise_full_well = 0;  // electrons at full scale; Poisson shot noise, 0 = off
  bool motion_blur = false;         // blur along the image motion of the last frame interval
  double shutter_fraction = 0.5;    // exposure time as a fraction of the frame interval
  double blur_depth = 1.5;          // m, scene depth assumed for the blur of linear motion
  int jpeg_quality = 0;             // 1..100 = JPEG round trip at that quality, 0 = off
};

// The camera's motion over the last frame interval, in the camera frame (OpenCV: x right, y down,
// z forward), as the episode runner gets it from the simulation.
struct CameraMotion {
  std::array<double, 3> angular_velocity = {0, 0, 0};  // rad/s
  std::array<double, 3> linear_velocity = {0, 0, 0};   // m/s
  double frame_interval = 1.0 / 30;                    // s
};

struct Intrinsics {
  double fx = 0, fy = 0;  // pixels
};

// Image-space motion (pixels, du right, dv down) of the principal point's scene point over the
// exposure: rotation plus translation at depth `depth` (the interaction matrix at x = y = 0).
std::array<double, 2> BlurVector(const CameraMotion& motion, const Intrinsics& k, double exposure,
                                 double depth);

// A normalised line kernel (CV_32F, odd square size) along `blur` (pixels); 1x1 when shorter than
// half a pixel.
cv::Mat LineKernel(const std::array<double, 2>& blur);

// Applies the effects to `rgb` (CV_8UC3); returns a new image. `seed` drives the noise.
cv::Mat ApplySensorEffects(const cv::Mat& rgb, const SensorEffectParams& params,
                           const CameraMotion& motion, const Intrinsics& k, uint64_t seed);

}  // namespace ffd::eval
