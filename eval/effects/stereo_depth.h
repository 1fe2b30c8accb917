// What an active-stereo depth camera like the Intel RealSense D435 makes of the renderer's exact
// depth, before the controller sees it. The error is modelled where the camera makes it, in
// disparity d = f B / z (native imager pixels), so it grows with the square of range:
//   sigma_z = z^2 sigma_d / (f B)
// Then, in this order:
//   - matching error: sigma_d, spatially correlated over the matching window (a smooth field on
//     a coarse grid) plus a white part;
//   - quantisation: disparity to the ASIC's subpixel step, depth to the z16 depth unit;
//   - holes (depth 0, as the camera reports them):
//       below the minimum range and beyond the maximum range,
//       in the stereo shadow: background the right imager cannot see beside a nearer object
//         (left of its left edge, D400 convention: the left imager is the reference),
//       at depth edges (the left-right consistency check fails there),
//       on dark surfaces (too little IR return) and on saturated (specular) pixels.
// The renderer's depth is taken to be the depth imager's, registered to colour (the D435 aligns
// depth to colour on the host; calibration_error.h models what that alignment gets wrong).
// Seeded and deterministic (scenes::Rng): the same depth, colour, parameters and seed give the
// same output on every standard library.
#pragma once

#include <cstdint>
#include <vector>

namespace ffd::eval {

// Defaults: Intel RealSense D435 at 848x480 (its recommended depth mode). Sources:
//   [DS] Intel RealSense D400 Series Product Family Datasheet, rev. 013 (2023): baseline 50 mm,
//        depth FOV 87 x 58 deg, minimum depth 0.195 m at 848x480, depth unit 1 mm (z16).
//   [TUNE] Grunnet-Jepsen et al., "Tuning depth cameras for best performance", Intel white paper
//        (2019): RMS error = z^2 x subpixel / (f x B), subpixel RMS 0.08 px on well-textured
//        targets, worse (0.1-0.2 px) on natural scenes; invalid band left of near objects.
struct StereoDepthParams {
  bool ideal = false;               // true: the renderer's depth as it is
  double baseline = 0.050;          // m [DS]
  double focal_px = 446.8;          // px, native: 424 / tan(87 deg / 2) at 848 px wide [DS]
  double subpixel_rms = 0.10;       // px, disparity error on foliage [TUNE]
  double correlated_share = 0.7;    // of the disparity variance, smooth over the matching window
  double correlation_px = 6;        // px at our resolution, grid step of the smooth part
  double subpixel_step = 1.0 / 32;  // px, disparity quantisation (5 subpixel bits)
  double depth_unit = 0.001;        // m, z16 [DS]
  double min_range = 0.195;         // m [DS]
  double max_range = 8.0;           // m, beyond which the D435 returns little outdoors
  double edge_jump = 0.05;          // relative depth jump to a neighbour that counts as an edge
  double edge_hole_p = 0.5;         // chance that an edge pixel fails the left-right check
  double dark_luma = 0.05;          // linear-ish luma (0..1) below which a surface is dark
  double dark_hole_p = 0.6;         // chance that a dark pixel has no depth
  double saturated_luma = 0.97;     // luma above which a pixel is saturated (specular)
  double saturated_hole_p = 0.6;
};

// `depth`: H x W metres along the optical axis, 0 where nothing was hit (sim::Frame's);
// `rgb`: H x W x 3 or empty (then no dark/specular holes); `fx_px`: our image's focal length,
// which scales native pixels (shadow widths, correlation) to ours. Returns the measured depth.
std::vector<float> ApplyStereoDepth(const std::vector<float>& depth,
                                    const std::vector<std::uint8_t>& rgb, int width, int height,
                                    double fx_px, const StereoDepthParams& params,
                                    std::uint64_t seed);

// The model's depth standard deviation at range z (m), before quantisation.
double StereoDepthSigma(const StereoDepthParams& params, double z);

// Width in our pixels of the stereo shadow left of an edge from z_near to z_far (m).
double StereoShadowWidth(const StereoDepthParams& params, double fx_px, double z_near,
                         double z_far);

}  // namespace ffd::eval
