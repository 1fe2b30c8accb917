// What the onboard camera makes of a rendered RGB frame before the detector sees it, in two parts:
//  - the camera look (CameraLook): the real camera's own rendering of the scene, applied to every
//    frame, in datasets and in the loop alike, unless the frames are asked to be ideal;
//  - scenario perturbations (SensorEffectParams): exposure, motion blur from the vehicle's
//    motion, shot and Gaussian noise, JPEG compression, in that order (the order light meets a
//    real sensor and its encoder), on top of the look.
// Seeded and deterministic: the same frame, parameters, motion and seed give the same bytes on
// every standard library (scenes::Rng).
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>

namespace ffd::eval {

// The camera look: a small-sensor camera's pipeline applied to the renderer's ideal frame, in
// this order: to linear light (gamma 2.2), exposure and white-balance gains, vignetting, lens
// blur, motion blur over the exposure time, shot and read noise, then a tone curve (gamma 2.2 with
// an S-shaped contrast boost), saturation, and a JPEG round trip. Defaults are set to bring the
// renders' brightness, contrast and colourfulness to those of the AppleBBCH81 orchard photos
// (docs/scenes.md, "Realism"); each number says where it comes from.
struct CameraLook {
  // Auto exposure meters a sunlit canopy brighter than MuJoCo's lighting renders it: the photos'
  // mean luma is about 0.5 EV above the renders'.
  double exposure_ev = 0.5;
  // Auto white balance gains (linear R, G, B): daylight photos are neutral to slightly warm.
  std::array<double, 3> white_balance = {1.04, 1.0, 0.96};
  // Contrast of the tone curve's S-shape, 0 = plain gamma; consumer "standard" picture styles
  // lift mid-tone contrast visibly (0.3 here).
  double contrast = 0.3;
  // Chroma gain after the tone curve; "standard" styles add about 10-20 % saturation.
  double saturation = 1.2;
  // Light lost at the image corners, relative (cos^4 falloff reaching this at the corner); small
  // lenses wide open lose 0.5-1 EV there (0.35 = 0.6 EV).
  double vignetting = 0.35;
  // Gaussian blur sigma, px: lens and demosaicing softness at the detector's resolution.
  double blur_sigma = 0.6;
  // Exposure time, s, for motion blur from the camera's own motion (0 = none): 1/250 s, a
  // daylight auto exposure.
  double exposure_time = 0.004;
  double blur_depth = 1.2;  // m, scene depth assumed for blur from translation
  // Shot noise: electrons at full scale (0 = off); a phone-class pixel holds a few thousand.
  double full_well = 4000;
  // Read noise, DN (of 255) of the linear signal.
  double read_noise = 1.0;
  // JPEG round trip quality (0 = off); the AppleBBCH81 crops are JPEG at quality 92.
  int jpeg_quality = 92;
};

struct SensorEffectParams {
  bool ideal = false;               // true: frames exactly as rendered, without the camera look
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

// Applies the camera look to `rgb` (CV_8UC3); returns a new image. `seed` drives the noise.
cv::Mat ApplyCameraLook(const cv::Mat& rgb, const CameraLook& look, const CameraMotion& motion,
                        const Intrinsics& k, uint64_t seed);

// A camera look drawn around `base` for domain randomisation (exposure, white balance, tone,
// saturation, vignetting, blur, noise, JPEG quality, and a camera motion for motion blur in
// `motion`), from `seed` alone.
CameraLook RandomCameraLook(const CameraLook& base, uint64_t seed, CameraMotion* motion);

// The whole camera: the default look (unless `params.ideal`), then the scenario perturbations.
cv::Mat ApplyCamera(const cv::Mat& rgb, const SensorEffectParams& params,
                    const CameraMotion& motion, const Intrinsics& k, uint64_t seed);

// Applies the scenario perturbations alone (no look) to `rgb` (CV_8UC3); returns a new image.
// `seed` drives the noise.
cv::Mat ApplySensorEffects(const cv::Mat& rgb, const SensorEffectParams& params,
                           const CameraMotion& motion, const Intrinsics& k, uint64_t seed);

}  // namespace ffd::eval
