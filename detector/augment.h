// Runtime augmentation (paper, "Comprehensive Data Augmentation"): colour perturbation (hue,
// saturation, brightness, contrast) with probability colour_p, random rotation, translation,
// scale and mirror as one affine warp about the image centre. Boxes are recomputed from the
// warped instance masks where the sample has them (as the paper does for rotation), otherwise from
// the warped box corners. Tensor ops only (grid_sample), no OpenCV.
#ifndef FFD_DETECTOR_AUGMENT_H_
#define FFD_DETECTOR_AUGMENT_H_

#include <array>
#include <random>
#include <vector>

#include "detector/dataset.h"

namespace ffd::detector {

struct AugmentOptions {
  double colour_p = 0.4;       // probability of the colour perturbation
  double brightness = 0.25;    // factor in [1 - b, 1 + b]
  double contrast = 0.25;      // factor in [1 - c, 1 + c]
  double saturation = 0.3;     // factor in [1 - s, 1 + s]
  double hue = 0.05;           // rotation in [-h, h] turns of the YIQ chroma plane
  double rotate_deg = 10.0;    // angle in [-r, r] degrees
  double translate_px = 50.0;  // shift in [-t, t] px on each axis
  double scale = 0.2;          // factor in [1 - s, 1 + s]
  bool mirror = true;          // left-right with probability 0.5
  // The real camera's look (paper's sim-to-real gap; issue 14), each part drawn per sample with
  // probability sensor_p: lens blur (Gaussian, sigma in [0, blur_px]), motion blur (a line of
  // length in [0, motion_px] at a random angle), exposure (gain 2^[-e, e] stops), read and shot
  // noise (sigma in [0, noise_dn] DN at mid-grey), JPEG (8x8 DCT quantisation with the standard
  // tables at quality in [jpeg_quality_min, 95], chroma 4:2:0).
  double sensor_p = 0.0;
  double blur_px = 1.5;
  double motion_px = 6.0;
  double exposure_stops = 0.7;
  double noise_dn = 8.0;
  int jpeg_quality_min = 40;
};

struct Sample {
  torch::Tensor image;         // [H, W, 3] uint8
  torch::Tensor instance_map;  // [H, W] int16, or undefined
  std::vector<BoxF> boxes;
  std::vector<int> instance_ids;  // per box, 0: no mask
};

// The forward map of the geometric part, input px -> output px (continuous coordinates).
using Affine = std::array<double, 6>;  // [a b c; d e f]: x' = a x + b y + c, y' = d x + e y + f
Affine MakeAffine(int width, int height, bool mirror, double angle_rad, double scale, double tx,
                  double ty);

// Warps image (bilinear), instance map (nearest) and boxes by `forward`. Boxes narrower or lower
// than 2 px after clipping to the image, or whose mask left the image, are dropped.
Sample WarpSample(const Sample& sample, const Affine& forward);

// The sensor part alone on [3, H, W] float RGB in [0, 1]; every draw comes from `rng`.
torch::Tensor SensorAugment(torch::Tensor rgb, const AugmentOptions& options, std::mt19937_64& rng);
// JPEG's lossy step on [3, H, W] float RGB in [0, 1]: YCbCr, chroma 4:2:0, 8x8 DCT quantised with
// the standard (Annex K) tables scaled to `quality` in [1, 100] as libjpeg does, and back.
torch::Tensor JpegQuantise(const torch::Tensor& rgb, int quality);

// Draws the augmentation from `rng` and applies it.
Sample Augment(const Sample& sample, const AugmentOptions& options, std::mt19937_64& rng);

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_AUGMENT_H_
