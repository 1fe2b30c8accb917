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

// Standard JPEG quantisation tables (ITU-T T.81 Annex K), row-major 8x8.
constexpr int kLumaQ[64] = {16, 11, 10, 16, 24,  40,  51,  61,  12, 12, 14, 19, 26,  58,  60,  55,
                            14, 13, 16, 24, 40,  57,  69,  56,  14, 17, 22, 29, 51,  87,  80,  62,
                            18, 22, 37, 56, 68,  109, 103, 77,  24, 35, 55, 64, 81,  104, 113, 92,
                            49, 64, 78, 87, 103, 121, 120, 101, 72, 92, 95, 98, 112, 100, 103, 99};
constexpr int kChromaQ[64] = {17, 18, 24, 47, 99, 99, 99, 99, 18, 21, 26, 66, 99, 99, 99, 99,
                              24, 26, 56, 99, 99, 99, 99, 99, 47, 66, 99, 99, 99, 99, 99, 99,
                              99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99,
                              99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99};

// libjpeg's quality scaling of a base table, entries clamped to [1, 255].
torch::Tensor QuantTable(const int* base, int quality) {
  const int q = std::clamp(quality, 1, 100);
  const int scale = q < 50 ? 5000 / q : 200 - 2 * q;
  std::vector<float> t(64);
  for (int i = 0; i < 64; ++i)
    t[i] = static_cast<float>(std::clamp((base[i] * scale + 50) / 100, 1, 255));
  return torch::tensor(t).view({8, 8});
}

// Orthonormal 8-point DCT-II matrix.
torch::Tensor DctMatrix() {
  std::vector<float> d(64);
  for (int k = 0; k < 8; ++k) {
    for (int n = 0; n < 8; ++n) {
      d[k * 8 + n] = static_cast<float>((k == 0 ? std::sqrt(1.0 / 8) : std::sqrt(2.0 / 8)) *
                                        std::cos(kPi * (2 * n + 1) * k / 16.0));
    }
  }
  return torch::tensor(d).view({8, 8});
}

// Quantises one [H, W] plane of values in 0..255 (H, W multiples of 8) blockwise.
torch::Tensor QuantisePlane(const torch::Tensor& plane, const torch::Tensor& table) {
  const int64_t h = plane.size(0), w = plane.size(1);
  const torch::Tensor d = DctMatrix();
  torch::Tensor blocks = (plane - 128).view({h / 8, 8, w / 8, 8}).permute({0, 2, 1, 3});
  torch::Tensor coef = d.matmul(blocks).matmul(d.t());
  coef = torch::round(coef / table) * table;
  blocks = d.t().matmul(coef).matmul(d);
  return blocks.permute({0, 2, 1, 3}).reshape({h, w}) + 128;
}

// A normalised 2-D kernel applied per channel with replicate padding; [3, H, W] in and out.
torch::Tensor Convolve(const torch::Tensor& x, const torch::Tensor& kernel) {
  namespace F = torch::nn::functional;
  const int64_t kh = kernel.size(0), kw = kernel.size(1);
  const torch::Tensor padded = F::pad(
      x.unsqueeze(1), F::PadFuncOptions({kw / 2, kw / 2, kh / 2, kh / 2}).mode(torch::kReplicate));
  return F::conv2d(padded, kernel.view({1, 1, kh, kw})).squeeze(1);
}

}  // namespace

torch::Tensor JpegQuantise(const torch::Tensor& rgb, int quality) {
  namespace F = torch::nn::functional;
  const int64_t h = rgb.size(1), w = rgb.size(2);
  const int64_t ph = (16 - h % 16) % 16, pw = (16 - w % 16) % 16;  // whole 4:2:0 macroblocks
  const torch::Tensor x =
      F::pad((rgb * 255).unsqueeze(0), F::PadFuncOptions({0, pw, 0, ph}).mode(torch::kReplicate))
          .squeeze(0);
  const torch::Tensor r = x[0], g = x[1], b = x[2];
  const torch::Tensor y = 0.299 * r + 0.587 * g + 0.114 * b;
  const torch::Tensor cb = -0.168736 * r - 0.331264 * g + 0.5 * b + 128;
  const torch::Tensor cr = 0.5 * r - 0.418688 * g - 0.081312 * b + 128;
  const torch::Tensor yq = QuantisePlane(y, QuantTable(kLumaQ, quality));
  auto chroma = [&](const torch::Tensor& c) {
    const torch::Tensor half =
        F::avg_pool2d(c.view({1, 1, c.size(0), c.size(1)}), F::AvgPool2dFuncOptions(2));
    const torch::Tensor q =
        QuantisePlane(half.squeeze(0).squeeze(0), QuantTable(kChromaQ, quality));
    return F::interpolate(q.view({1, 1, q.size(0), q.size(1)}),
                          F::InterpolateFuncOptions()
                              .scale_factor(std::vector<double>{2, 2})
                              .mode(torch::kNearest))
        .squeeze(0)
        .squeeze(0);
  };
  const torch::Tensor cbq = chroma(cb) - 128, crq = chroma(cr) - 128;
  const torch::Tensor out =
      torch::stack({yq + 1.402 * crq, yq - 0.344136 * cbq - 0.714136 * crq, yq + 1.772 * cbq});
  return (out.slice(1, 0, h).slice(2, 0, w) / 255).clamp(0.0, 1.0);
}

torch::Tensor SensorAugment(torch::Tensor x, const AugmentOptions& o, std::mt19937_64& rng) {
  auto draw = [&] { return Uniform(rng, 0, 1) < o.sensor_p; };
  if (draw() && o.blur_px > 0) {  // lens blur / defocus
    const double sigma = Uniform(rng, 0.3, o.blur_px);
    const int r = std::max(1, static_cast<int>(std::ceil(2.5 * sigma)));
    const torch::Tensor t = torch::arange(-r, r + 1, torch::kFloat32);
    const torch::Tensor g1 = torch::exp(-t * t / static_cast<float>(2 * sigma * sigma));
    const torch::Tensor g = torch::outer(g1, g1);
    x = Convolve(x, g / g.sum());
  }
  if (draw() && o.motion_px > 0) {  // motion blur: a line through the kernel's centre
    const double length = Uniform(rng, 1, o.motion_px), angle = Uniform(rng, 0, kPi);
    const int r = static_cast<int>(std::ceil(length / 2));
    torch::Tensor k = torch::zeros({2 * r + 1, 2 * r + 1});
    auto acc = k.accessor<float, 2>();
    for (int s = 0; s <= 4 * r; ++s) {
      const double u = -length / 2 + length * s / std::max(1, 4 * r);
      acc[static_cast<int>(std::lround(r + u * std::sin(angle)))]
         [static_cast<int>(std::lround(r + u * std::cos(angle)))] += 1;
    }
    x = Convolve(x, k / k.sum());
  }
  if (draw() && o.exposure_stops > 0) {  // exposure error, then the clipped sensor
    x = (x * std::pow(2.0, Uniform(rng, -o.exposure_stops, o.exposure_stops))).clamp(0.0, 1.0);
  }
  if (draw() && o.noise_dn > 0) {  // read noise plus shot noise growing with the signal
    const double sigma = Uniform(rng, 0, o.noise_dn) / 255.0;
    std::normal_distribution<float> n01(0.f, 1.f);
    torch::Tensor z = torch::empty(x.sizes());
    float* p = z.data_ptr<float>();
    for (int64_t i = 0; i < z.numel(); ++i) p[i] = n01(rng);
    x = (x + z * static_cast<float>(sigma) * torch::sqrt(0.25 + x * 1.5)).clamp(0.0, 1.0);
  }
  if (draw() && o.jpeg_quality_min < 95) {
    x = JpegQuantise(x, static_cast<int>(std::lround(Uniform(rng, o.jpeg_quality_min, 95))));
  }
  return x;
}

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
    BoxF b;
    if (out.instance_map.defined() && id > 0) {
      const auto& e = extent[static_cast<size_t>(id)];
      if (e[2] <= e[0]) continue;  // the instance left the image
      b = {static_cast<float>(e[0]), static_cast<float>(e[1]), static_cast<float>(e[2]),
           static_cast<float>(e[3])};
    } else {
      const BoxF& s = sample.boxes[k];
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
  if (colour || o.sensor_p > 0) {
    torch::Tensor x = out.image.permute({2, 0, 1}).to(torch::kFloat32) / 255.0;
    if (colour) x = Colour(x, o, rng);
    if (o.sensor_p > 0) x = SensorAugment(x, o, rng);
    out.image = (x * 255.0).round().to(torch::kUInt8).permute({1, 2, 0}).contiguous();
  }
  return out;
}

}  // namespace ffd::detector
