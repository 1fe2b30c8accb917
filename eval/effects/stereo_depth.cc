#include "eval/effects/stereo_depth.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "scenes/rng.h"
#include "scenes/seeds.h"

namespace ffd::eval {
namespace {

void CheckParams(const StereoDepthParams& p) {
  auto positive = [](double v, const char* key) {
    if (!(v > 0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("stereo depth: ") + key + " must be > 0, got " +
                                  std::to_string(v));
  };
  auto share = [](double v, const char* key) {
    if (!(v >= 0 && v <= 1))
      throw std::invalid_argument(std::string("stereo depth: ") + key + " must be in [0, 1], got " +
                                  std::to_string(v));
  };
  positive(p.baseline, "baseline");
  positive(p.focal_px, "focal_px");
  positive(p.correlation_px, "correlation_px");
  positive(p.max_range, "max_range");
  positive(p.edge_jump, "edge_jump");
  if (!(p.subpixel_rms >= 0))
    throw std::invalid_argument("stereo depth: subpixel_rms must be >= 0");
  if (!(p.subpixel_step >= 0))
    throw std::invalid_argument("stereo depth: subpixel_step must be >= 0");
  if (!(p.depth_unit >= 0)) throw std::invalid_argument("stereo depth: depth_unit must be >= 0");
  if (!(p.min_range >= 0 && p.min_range < p.max_range))
    throw std::invalid_argument("stereo depth: min_range must be in [0, max_range)");
  share(p.correlated_share, "correlated_share");
  share(p.edge_hole_p, "edge_hole_p");
  share(p.dark_hole_p, "dark_hole_p");
  share(p.saturated_hole_p, "saturated_hole_p");
  share(p.dark_luma, "dark_luma");
  share(p.saturated_luma, "saturated_luma");
}

// Unit-variance smooth noise: N(0, 1) on a grid of step `cell` px, bilinear in between, divided
// by the interpolation's own standard deviation so that every pixel has variance 1.
std::vector<float> SmoothField(int w, int h, double cell, scenes::Rng* rng) {
  const int gw = static_cast<int>(std::ceil(w / cell)) + 2;
  const int gh = static_cast<int>(std::ceil(h / cell)) + 2;
  std::vector<double> grid(static_cast<size_t>(gw) * gh);
  for (double& g : grid) g = rng->Normal();
  std::vector<float> out(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    const double gy = y / cell;
    const int y0 = static_cast<int>(gy);
    const double fy = gy - y0;
    for (int x = 0; x < w; ++x) {
      const double gx = x / cell;
      const int x0 = static_cast<int>(gx);
      const double fx = gx - x0;
      const double w00 = (1 - fx) * (1 - fy), w10 = fx * (1 - fy), w01 = (1 - fx) * fy,
                   w11 = fx * fy;
      const size_t i = static_cast<size_t>(y0) * gw + x0;
      const double v =
          w00 * grid[i] + w10 * grid[i + 1] + w01 * grid[i + gw] + w11 * grid[i + gw + 1];
      out[static_cast<size_t>(y) * w + x] =
          static_cast<float>(v / std::sqrt(w00 * w00 + w10 * w10 + w01 * w01 + w11 * w11));
    }
  }
  return out;
}

// Pixels of row `row` that the right imager cannot see: x is hidden when a pixel right of it
// lands at or left of x's own match, x - d(x), with d the disparity in our pixels (0 = no hit).
void MarkShadow(const float* depth, int w, double fb_ours, std::vector<char>* hidden_row) {
  double leftmost = std::numeric_limits<double>::infinity();  // min over x' > x of x' - d(x')
  for (int x = w - 1; x >= 0; --x) {
    const double d = depth[x] > 0 ? fb_ours / depth[x] : 0.0;
    const double match = x - d;
    (*hidden_row)[x] = leftmost < match - 1e-9;
    leftmost = std::min(leftmost, match);
  }
}

bool IsEdge(const std::vector<float>& depth, int w, int h, int x, int y, double jump) {
  const float z = depth[static_cast<size_t>(y) * w + x];
  const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
  for (int k = 0; k < 4; ++k) {
    const int nx = x + dx[k], ny = y + dy[k];
    if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
    const float n = depth[static_cast<size_t>(ny) * w + nx];
    if (n <= 0 || std::abs(n - z) > jump * std::min(n, z)) return true;
  }
  return false;
}

}  // namespace

double StereoDepthSigma(const StereoDepthParams& p, double z) {
  return z * z * p.subpixel_rms / (p.focal_px * p.baseline);
}

double StereoShadowWidth(const StereoDepthParams& p, double fx_px, double z_near, double z_far) {
  return fx_px * p.baseline * (1.0 / z_near - 1.0 / z_far);
}

std::vector<float> ApplyStereoDepth(const std::vector<float>& depth,
                                    const std::vector<std::uint8_t>& rgb, int width, int height,
                                    double fx_px, const StereoDepthParams& p, std::uint64_t seed) {
  const size_t n = static_cast<size_t>(width) * height;
  if (width <= 0 || height <= 0 || depth.size() != n)
    throw std::invalid_argument("stereo depth: depth has " + std::to_string(depth.size()) +
                                " values for a " + std::to_string(width) + "x" +
                                std::to_string(height) + " image");
  if (!rgb.empty() && rgb.size() != 3 * n)
    throw std::invalid_argument("stereo depth: rgb has " + std::to_string(rgb.size()) +
                                " bytes, expected " + std::to_string(3 * n));
  if (p.ideal) return depth;
  CheckParams(p);
  if (!(fx_px > 0)) throw std::invalid_argument("stereo depth: fx_px must be > 0");

  scenes::Rng field_rng(scenes::DeriveSeed(seed, "stereo_depth_field"));
  scenes::Rng rng(scenes::DeriveSeed(seed, "stereo_depth_pixels"));
  const std::vector<float> smooth = SmoothField(width, height, p.correlation_px, &field_rng);
  const double a = std::sqrt(p.correlated_share), b = std::sqrt(1 - p.correlated_share);
  const double fb_native = p.focal_px * p.baseline, fb_ours = fx_px * p.baseline;

  std::vector<float> out(n, 0.0f);
  std::vector<char> hidden(static_cast<size_t>(width));
  for (int y = 0; y < height; ++y) {
    const float* row = depth.data() + static_cast<size_t>(y) * width;
    MarkShadow(row, width, fb_ours, &hidden);
    for (int x = 0; x < width; ++x) {
      const size_t i = static_cast<size_t>(y) * width + x;
      // Draw every pixel's variates whether it is used or not, so that one pixel's fate never
      // shifts another's noise.
      const double white = rng.Normal();
      const double u_edge = rng.Uniform01(), u_surface = rng.Uniform01();
      const float z = row[x];
      if (!(z > 0) || z < p.min_range || z > p.max_range || hidden[x]) continue;
      if (u_edge < p.edge_hole_p && IsEdge(depth, width, height, x, y, p.edge_jump)) continue;
      if (!rgb.empty()) {
        const double luma =
            (0.299 * rgb[3 * i] + 0.587 * rgb[3 * i + 1] + 0.114 * rgb[3 * i + 2]) / 255.0;
        if (luma < p.dark_luma && u_surface < p.dark_hole_p) continue;
        if (luma > p.saturated_luma && u_surface < p.saturated_hole_p) continue;
      }
      double d = fb_native / z + p.subpixel_rms * (a * smooth[i] + b * white);
      if (p.subpixel_step > 0) d = std::round(d / p.subpixel_step) * p.subpixel_step;
      if (!(d > 0)) continue;
      double zm = fb_native / d;
      if (p.depth_unit > 0) zm = std::round(zm / p.depth_unit) * p.depth_unit;
      if (zm < p.min_range || zm > p.max_range) continue;
      out[i] = static_cast<float>(zm);
    }
  }
  return out;
}

}  // namespace ffd::eval
