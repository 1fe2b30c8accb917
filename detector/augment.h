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
};

struct Sample {
  torch::Tensor image;         // [H, W, 3] uint8
  torch::Tensor instance_map;  // [H, W] int16, or undefined
  std::vector<Box> boxes;
  std::vector<int> instance_ids;  // per box, 0: no mask
};

// The forward map of the geometric part, input px -> output px (continuous coordinates).
using Affine = std::array<double, 6>;  // [a b c; d e f]: x' = a x + b y + c, y' = d x + e y + f
Affine MakeAffine(int width, int height, bool mirror, double angle_rad, double scale, double tx,
                  double ty);

// Warps image (bilinear), instance map (nearest) and boxes by `forward`. Boxes narrower or lower
// than 2 px after clipping to the image, or whose mask left the image, are dropped.
Sample WarpSample(const Sample& sample, const Affine& forward);

// Draws the augmentation from `rng` and applies it.
Sample Augment(const Sample& sample, const AugmentOptions& options, std::mt19937_64& rng);

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_AUGMENT_H_
