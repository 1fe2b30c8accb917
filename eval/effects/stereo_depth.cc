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
// by the interpolation's own standard deviation so that every pixel has variance 1. The weights
// and their norm are separable, so they are computed once per column and per row.
std::vector<float> SmoothField(int w, int h, double cell, scenes::Rng* rng) {
  const int gw = static_cast<int>(std::ceil(w / cell)) + 2;
  const int gh = static_cast<int>(std::ceil(h / cell)) + 2;
  std::vector<double> grid(static_cast<size_t>(gw) * gh);
  for (double& g : grid) g = rng->Normal();
  struct Axis {
    int i0;
    double f, norm;
  };
  auto axis = [cell](int n) {
    std::vector<Axis> a(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k) {
      const double g = k / cell;
      const int i0 = static_cast<int>(g);
      const double f = g - i0;
      a[static_cast<size_t>(k)] = {i0, f, 1.0 / std::sqrt((1 - f) * (1 - f) + f * f)};
    }
    return a;
  };
  const std::vector<Axis> ax = axis(w), ay = axis(h);
  std::vector<float> out(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    const Axis& v = ay[static_cast<size_t>(y)];
    const double* r0 = grid.data() + static_cast<size_t>(v.i0) * gw;
    const double* r1 = r0 + gw;
    for (int x = 0; x < w; ++x) {
      const Axis& u = ax[static_cast<size_t>(x)];
      const double top = (1 - u.f) * r0[u.i0] + u.f * r0[u.i0 + 1];
      const double bottom = (1 - u.f) * r1[u.i0] + u.f * r1[u.i0 + 1];
      out[static_cast<size_t>(y) * w + x] =
          static_cast<float>(((1 - v.f) * top + v.f * bottom) * u.norm * v.norm);
    }
  }
  return out;
}

// Standard normal quantile, Acklam's rational approximation (relative error below 1.2e-9).
double NormalQuantile(double p) {
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double lo = 0.02425;
  if (p < lo || p > 1 - lo) {
    const double q = std::sqrt(-2 * std::log(p < lo ? p : 1 - p));
    const double x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
                     ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
    return p < lo ? x : -x;
  }
  const double q = p - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
}

// 65536 standard-normal quantiles: one 16-bit draw picks a normal variate (tails cut at 4.3
// sigma), so each pixel needs one generator call for its noise and both hole draws.
const std::vector<float>& NormalTable() {
  static const std::vector<float> table = [] {
    std::vector<float> t(1 << 16);
    for (size_t k = 0; k < t.size(); ++k)
      t[k] = static_cast<float>(NormalQuantile((k + 0.5) / static_cast<double>(t.size())));
    return t;
  }();
  return table;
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
  const std::vector<float>& normals = NormalTable();
  std::vector<char> hidden(static_cast<size_t>(width));
  for (int y = 0; y < height; ++y) {
    const float* row = depth.data() + static_cast<size_t>(y) * width;
    MarkShadow(row, width, fb_ours, &hidden);
    for (int x = 0; x < width; ++x) {
      const size_t i = static_cast<size_t>(y) * width + x;
      // One draw per pixel, used or not, so that one pixel's fate never shifts another's noise:
      // 16 bits pick the white noise, 24 bits each the edge and the surface chances.
      const std::uint64_t bits = rng.Bits();
      const double white = normals[bits >> 48];
      const double u_edge = static_cast<double>((bits >> 24) & 0xFFFFFF) * 0x1.0p-24;
      const double u_surface = static_cast<double>(bits & 0xFFFFFF) * 0x1.0p-24;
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
