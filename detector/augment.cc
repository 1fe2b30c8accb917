#include "detector/augment.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace ffd::detector {
namespace {

constexpr double kPi = 3.14159265358979323846;

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

using Mat3 = std::array<double, 9>;  // row-major 3x3

Mat3 Mul(const Mat3& a, const Mat3& b) {
  Mat3 c{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) c[i * 3 + j] += a[i * 3 + k] * b[k * 3 + j];
    }
  }
  return c;
}

Mat3 FromAffine(const Affine& a) { return {a[0], a[1], a[2], a[3], a[4], a[5], 0, 0, 1}; }

// Inverse of an affine 3x3 (last row 0 0 1).
Mat3 InverseAffine(const Mat3& m) {
  const double det = m[0] * m[4] - m[1] * m[3];
  const double ia = m[4] / det, ib = -m[1] / det, id = -m[3] / det, ie = m[0] / det;
  return {ia, ib, -(ia * m[2] + ib * m[5]), id, ie, -(id * m[2] + ie * m[5]), 0, 0, 1};
}

void Apply(const Affine& a, double x, double y, double* ox, double* oy) {
  *ox = a[0] * x + a[1] * y + a[2];
  *oy = a[3] * x + a[4] * y + a[5];
}

// Colour perturbation on [3, H, W] float in [0, 1].
torch::Tensor Colour(torch::Tensor x, const AugmentOptions& o, std::mt19937_64& rng) {
  const double b = Uniform(rng, 1 - o.brightness, 1 + o.brightness);
  const double c = Uniform(rng, 1 - o.contrast, 1 + o.contrast);
  const double s = Uniform(rng, 1 - o.saturation, 1 + o.saturation);
  const double h = Uniform(rng, -o.hue, o.hue) * 2 * kPi;
  x = x * b;
  const torch::Tensor gray = 0.299 * x[0] + 0.587 * x[1] + 0.114 * x[2];  // [H, W]
  x = (x - gray.mean()) * c + gray.mean();
  const torch::Tensor gray2 = (0.299 * x[0] + 0.587 * x[1] + 0.114 * x[2]).unsqueeze(0);
  x = gray2 + (x - gray2) * s;
  // Hue: rotate the chroma plane of YIQ.
  const torch::Tensor to_yiq =
      torch::tensor({0.299f, 0.587f, 0.114f, 0.596f, -0.274f, -0.322f, 0.211f, -0.523f, 0.312f})
          .view({3, 3});
  const float ch = static_cast<float>(std::cos(h)), sh = static_cast<float>(std::sin(h));
  const torch::Tensor rot = torch::tensor({1.f, 0.f, 0.f, 0.f, ch, -sh, 0.f, sh, ch}).view({3, 3});
  const torch::Tensor m = torch::inverse(to_yiq).matmul(rot).matmul(to_yiq);
  x = m.matmul(x.reshape({3, -1})).reshape(x.sizes());
  return x.clamp(0.0, 1.0);
}

}  // namespace

Affine MakeAffine(int width, int height, bool mirror, double angle_rad, double scale, double tx,
                  double ty) {
  const double cx = 0.5 * width, cy = 0.5 * height;
  const Mat3 flip = mirror ? Mat3{-1, 0, static_cast<double>(width), 0, 1, 0, 0, 0, 1}
                           : Mat3{1, 0, 0, 0, 1, 0, 0, 0, 1};
  const Mat3 to_centre{1, 0, -cx, 0, 1, -cy, 0, 0, 1};
  const double co = std::cos(angle_rad) * scale, si = std::sin(angle_rad) * scale;
  const Mat3 rot_scale{co, -si, 0, si, co, 0, 0, 0, 1};
  const Mat3 back{1, 0, cx + tx, 0, 1, cy + ty, 0, 0, 1};
  const Mat3 f = Mul(back, Mul(rot_scale, Mul(to_centre, flip)));
  return {f[0], f[1], f[2], f[3], f[4], f[5]};
}

Sample WarpSample(const Sample& sample, const Affine& forward) {
  const int64_t h = sample.image.size(0), w = sample.image.size(1);
  // affine_grid maps output to input in normalised coordinates (align_corners = false):
  // x_n = 2 u / W - 1 for continuous pixel coordinate u.
  const Mat3 norm{2.0 / w, 0, -1, 0, 2.0 / h, -1, 0, 0, 1};
  const Mat3 unnorm{w / 2.0, 0, w / 2.0, 0, h / 2.0, h / 2.0, 0, 0, 1};
  const Mat3 theta3 = Mul(norm, Mul(InverseAffine(FromAffine(forward)), unnorm));
  const torch::Tensor theta =
      torch::tensor({static_cast<float>(theta3[0]), static_cast<float>(theta3[1]),
                     static_cast<float>(theta3[2]), static_cast<float>(theta3[3]),
                     static_cast<float>(theta3[4]), static_cast<float>(theta3[5])})
          .view({1, 2, 3});
  namespace F = torch::nn::functional;
  const torch::Tensor grid = F::affine_grid(theta, {1, 3, h, w}, /*align_corners=*/false);
  Sample out;
  const torch::Tensor img = sample.image.permute({2, 0, 1}).unsqueeze(0).to(torch::kFloat32);
  out.image = F::grid_sample(img, grid,
                             F::GridSampleFuncOptions()
                                 .mode(torch::kBilinear)
                                 .padding_mode(torch::kZeros)
                                 .align_corners(false))
                  .squeeze(0)
                  .permute({1, 2, 0})
                  .round()
                  .clamp(0, 255)
                  .to(torch::kUInt8)
                  .contiguous();
  if (sample.instance_map.defined()) {
    const torch::Tensor map = sample.instance_map.unsqueeze(0).unsqueeze(0).to(torch::kFloat32);
    out.instance_map = F::grid_sample(map, grid,
                                      F::GridSampleFuncOptions()
                                          .mode(torch::kNearest)
                                          .padding_mode(torch::kZeros)
                                          .align_corners(false))
                           .squeeze(0)
                           .squeeze(0)
                           .round()
                           .to(torch::kInt16)
                           .contiguous();
  }
  // Tight boxes of every instance in the warped map, in one pass over its pixels.
  std::vector<std::array<int64_t, 4>> extent;  // per id: x0, y0, x1, y1 (exclusive)
  if (out.instance_map.defined()) {
    int max_id = 0;
    for (int id : sample.instance_ids) max_id = std::max(max_id, id);
    extent.assign(static_cast<size_t>(max_id) + 1, {w, h, 0, 0});
    const int16_t* map = out.instance_map.data_ptr<int16_t>();
    for (int64_t y = 0; y < h; ++y) {
      for (int64_t x = 0; x < w; ++x) {
        const int id = map[y * w + x];
        if (id <= 0 || id > max_id) continue;
        auto& e = extent[static_cast<size_t>(id)];
        e[0] = std::min(e[0], x);
        e[1] = std::min(e[1], y);
        e[2] = std::max(e[2], x + 1);
        e[3] = std::max(e[3], y + 1);
      }
    }
  }
  for (size_t k = 0; k < sample.boxes.size(); ++k) {
    const int id = k < sample.instance_ids.size() ? sample.instance_ids[k] : 0;
    Box b;
    if (out.instance_map.defined() && id > 0) {
      const auto& e = extent[static_cast<size_t>(id)];
      if (e[2] <= e[0]) continue;  // the instance left the image
      b = {static_cast<float>(e[0]), static_cast<float>(e[1]), static_cast<float>(e[2]),
           static_cast<float>(e[3])};
    } else {
      const Box& s = sample.boxes[k];
      double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
      for (const auto& [x, y] :
           {std::pair<double, double>{s.x0, s.y0}, {s.x1, s.y0}, {s.x0, s.y1}, {s.x1, s.y1}}) {
        double ox = 0, oy = 0;
        Apply(forward, x, y, &ox, &oy);
        x0 = std::min(x0, ox);
        y0 = std::min(y0, oy);
        x1 = std::max(x1, ox);
        y1 = std::max(y1, oy);
      }
      b = {static_cast<float>(std::clamp(x0, 0.0, static_cast<double>(w))),
           static_cast<float>(std::clamp(y0, 0.0, static_cast<double>(h))),
           static_cast<float>(std::clamp(x1, 0.0, static_cast<double>(w))),
           static_cast<float>(std::clamp(y1, 0.0, static_cast<double>(h)))};
    }
    if (b.Width() < 2.f || b.Height() < 2.f) continue;
    out.boxes.push_back(b);
    out.instance_ids.push_back(id);
  }
  return out;
}

Sample Augment(const Sample& sample, const AugmentOptions& o, std::mt19937_64& rng) {
  const int w = static_cast<int>(sample.image.size(1)), h = static_cast<int>(sample.image.size(0));
  const bool mirror = o.mirror && (rng() & 1) != 0;
  const double angle = Uniform(rng, -o.rotate_deg, o.rotate_deg) * kPi / 180.0;
  const double scale = Uniform(rng, 1 - o.scale, 1 + o.scale);
  const double tx = Uniform(rng, -o.translate_px, o.translate_px);
  const double ty = Uniform(rng, -o.translate_px, o.translate_px);
  const bool colour = Uniform(rng, 0, 1) < o.colour_p;
  Sample out = (mirror || angle != 0 || scale != 1 || tx != 0 || ty != 0)
                   ? WarpSample(sample, MakeAffine(w, h, mirror, angle, scale, tx, ty))
                   : sample;
  if (colour) {
    const torch::Tensor x = out.image.permute({2, 0, 1}).to(torch::kFloat32) / 255.0;
    out.image =
        (Colour(x, o, rng) * 255.0).round().to(torch::kUInt8).permute({1, 2, 0}).contiguous();
  }
  return out;
}

}  // namespace ffd::detector
