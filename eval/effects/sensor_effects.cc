#include "eval/effects/sensor_effects.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenes/rng.h"

namespace ffd::eval {
namespace {

constexpr double kGamma = 2.2;  // sRGB approximated by a pure power law

cv::Mat Exposure(const cv::Mat& rgb, double ev) {
  cv::Mat lut(1, 256, CV_8U);
  const double gain = std::pow(2.0, ev);
  for (int v = 0; v < 256; ++v) {
    const double linear = std::pow(v / 255.0, kGamma) * gain;
    lut.at<uint8_t>(v) =
        cv::saturate_cast<uint8_t>(255.0 * std::pow(std::min(linear, 1.0), 1.0 / kGamma));
  }
  cv::Mat out;
  cv::LUT(rgb, lut, out);
  return out;
}

// The standard normal's inverse CDF: Acklam's rational approximation (relative error 1e-9),
// then one Halley step on erfc, which brings it to double precision.
double InverseNormalCdf(double p) {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  auto tail = [&](double q) {
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  };
  double x;
  if (p < 0.02425) {
    x = tail(std::sqrt(-2 * std::log(p)));
  } else if (p > 1 - 0.02425) {
    x = -tail(std::sqrt(-2 * std::log(1 - p)));
  } else {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  }
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2 * M_PI) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

// Noise by table lookup: the N(0, 1) quantiles at (i + 0.5) / 2^16. Box-Muller per pixel cost
// 12 ms a 320x256 frame, as much as rendering it; this is about 2 ms. Once rounded to 8 bits the
// noise is the same distribution (the table's standard deviation is 0.99999, its tails end at 4.3
// sigma).
constexpr int kNormalTableBits = 16;
const std::vector<float>& NormalQuantiles() {
  static const std::vector<float> table = [] {
    const int n = 1 << kNormalTableBits;
    std::vector<float> t(n);
    for (int i = 0; i < n; ++i) t[i] = static_cast<float>(InverseNormalCdf((i + 0.5) / n));
    return t;
  }();
  return table;
}

// N(0, 1) draws from the quantile table, 16 random bits each (four per 64-bit draw).
class TableNormal {
 public:
  explicit TableNormal(uint64_t seed) : bits_(seed), table_(NormalQuantiles()) {}
  double Next() {
    if (left_ == 0) {
      word_ = bits_();
      left_ = 64 / kNormalTableBits;
    }
    const float z = table_[word_ & ((1u << kNormalTableBits) - 1)];
    word_ >>= kNormalTableBits;
    --left_;
    return z;
  }

 private:
  std::mt19937_64 bits_;
  const std::vector<float>& table_;
  uint64_t word_ = 0;
  int left_ = 0;  // 16-bit indices left in `word_`
};

// Poisson(lambda), portable: Knuth's product method for small means, the normal approximation
// (error below 1 % of sigma) above 30.
double Poisson(scenes::Rng& rng, TableNormal& normal, double lambda) {
  if (lambda <= 0) return 0;
  if (lambda > 30) return std::max(0.0, std::round(lambda + std::sqrt(lambda) * normal.Next()));
  const double limit = std::exp(-lambda);
  double p = rng.Uniform01();
  int k = 0;
  while (p > limit) {
    p *= rng.Uniform01();
    ++k;
  }
  return k;
}

void AddNoise(cv::Mat* img, double full_well, double sigma, uint64_t seed) {
  scenes::Rng rng(seed);                             // Knuth's uniforms
  TableNormal normal(seed ^ 0x9e3779b97f4a7c15ULL);  // shot noise (large means) and read noise
  for (int y = 0; y < img->rows; ++y) {
    uint8_t* row = img->ptr<uint8_t>(y);
    for (int i = 0; i < img->cols * img->channels(); ++i) {
      double v = row[i];
      if (full_well > 0) v = Poisson(rng, normal, v / 255.0 * full_well) * 255.0 / full_well;
      if (sigma > 0) v += sigma * normal.Next();
      row[i] = cv::saturate_cast<uint8_t>(std::round(v));
    }
  }
}

cv::Mat JpegRoundTrip(const cv::Mat& rgb, int quality) {
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);  // the encoder's YCbCr assumes BGR order
  std::vector<uint8_t> bytes;
  if (!cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, quality}))
    throw std::runtime_error("sensor effects: JPEG encoding failed at quality " +
                             std::to_string(quality));
  cv::Mat decoded = cv::imdecode(bytes, cv::IMREAD_COLOR);
  cv::Mat out;
  cv::cvtColor(decoded, out, cv::COLOR_BGR2RGB);
  return out;
}

}  // namespace

std::array<double, 2> BlurVector(const CameraMotion& m, const Intrinsics& k, double exposure,
                                 double depth) {
  const auto& w = m.angular_velocity;
  const auto& v = m.linear_velocity;
  // Image velocity of the point on the optical axis: x' = -vx/Z - wy, y' = -vy/Z + wx.
  const double xdot = -v[0] / depth - w[1];
  const double ydot = -v[1] / depth + w[0];
  return {k.fx * xdot * exposure, k.fy * ydot * exposure};
}

cv::Mat LineKernel(const std::array<double, 2>& blur) {
  const double length = std::hypot(blur[0], blur[1]);
  if (length < 0.5) return cv::Mat::ones(1, 1, CV_32F);
  const int half = static_cast<int>(std::ceil(length / 2)) + 1;
  const int size = 2 * half + 1;
  cv::Mat kernel = cv::Mat::zeros(size, size, CV_32F);
  const int samples = static_cast<int>(std::ceil(length * 4)) + 1;
  for (int i = 0; i < samples; ++i) {
    const double s = static_cast<double>(i) / (samples - 1) - 0.5;  // -0.5 .. 0.5
    const double x = half + s * blur[0], y = half + s * blur[1];
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const double fx = x - x0, fy = y - y0;
    // Bilinear splat: sub-pixel directions stay exact.
    kernel.at<float>(y0, x0) += static_cast<float>((1 - fx) * (1 - fy));
    kernel.at<float>(y0, x0 + 1) += static_cast<float>(fx * (1 - fy));
    kernel.at<float>(y0 + 1, x0) += static_cast<float>((1 - fx) * fy);
    kernel.at<float>(y0 + 1, x0 + 1) += static_cast<float>(fx * fy);
  }
  return kernel / cv::sum(kernel)[0];
}

namespace {

// Light left at radius r (0 at the centre, 1 at the corner): cos^4 of the field angle, tan of
// which grows with r, scaled so the corner keeps 1 - strength.
cv::Mat VignetteMap(int rows, int cols, double strength) {
  cv::Mat map(rows, cols, CV_32F);
  const double a = 1 / std::sqrt(std::max(1e-6, 1 - strength)) - 1;
  const double cx = 0.5 * cols, cy = 0.5 * rows, rc2 = cx * cx + cy * cy;
  for (int y = 0; y < rows; ++y) {
    float* row = map.ptr<float>(y);
    for (int x = 0; x < cols; ++x) {
      const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
      const double q = 1 + a * (dx * dx + dy * dy) / rc2;
      row[x] = static_cast<float>(1 / (q * q));
    }
  }
  return map;
}

// Tone curve from linear light in [0, 1] to display values in [0, 1]: gamma 2.2, then an S-curve
// (smoothstep blend) of strength `contrast`; a table of kToneSize entries over [0, 1].
constexpr int kToneSize = 16384;
std::vector<float> ToneTable(double contrast) {
  std::vector<float> t(kToneSize);
  for (int i = 0; i < kToneSize; ++i) {
    const double s = std::pow(static_cast<double>(i) / (kToneSize - 1), 1 / kGamma);
    t[i] = static_cast<float>(s + contrast * (s * s * (3 - 2 * s) - s));
  }
  return t;
}

}  // namespace

cv::Mat ApplyCameraLook(const cv::Mat& rgb, const CameraLook& look, const CameraMotion& motion,
                        const Intrinsics& k, uint64_t seed) {
  if (rgb.type() != CV_8UC3)
    throw std::invalid_argument("camera look: expected an 8-bit RGB image (CV_8UC3), got type " +
                                std::to_string(rgb.type()));
  // To linear light, with exposure and white-balance gains (one table per channel), vignetted.
  float to_linear[3][256];
  const double gain = std::pow(2.0, look.exposure_ev);
  for (int c = 0; c < 3; ++c) {
    for (int v = 0; v < 256; ++v)
      to_linear[c][v] =
          static_cast<float>(std::pow(v / 255.0, kGamma) * gain * look.white_balance[c]);
  }
  // The vignette and the tone table change only with the look: kept per thread between frames
  // (rebuilding them cost about 1 ms of every in-loop frame).
  thread_local struct {
    int rows = -1, cols = -1;
    double strength = 0, contrast = 0;
    cv::Mat vignette;
    std::vector<float> tone;
  } cache;
  if (cache.rows != rgb.rows || cache.cols != rgb.cols || cache.strength != look.vignetting) {
    cache.vignette = VignetteMap(rgb.rows, rgb.cols, look.vignetting);
    cache.rows = rgb.rows;
    cache.cols = rgb.cols;
    cache.strength = look.vignetting;
  }
  if (cache.tone.empty() || cache.contrast != look.contrast) {
    cache.tone = ToneTable(look.contrast);
    cache.contrast = look.contrast;
  }
  const cv::Mat& vignette = cache.vignette;
  cv::Mat lin(rgb.rows, rgb.cols, CV_32FC3);
  for (int y = 0; y < rgb.rows; ++y) {
    const uint8_t* in = rgb.ptr<uint8_t>(y);
    const float* vig = vignette.ptr<float>(y);
    float* out = lin.ptr<float>(y);
    for (int x = 0; x < rgb.cols; ++x) {
      for (int c = 0; c < 3; ++c) out[3 * x + c] = to_linear[c][in[3 * x + c]] * vig[x];
    }
  }
  if (look.blur_sigma > 0)
    cv::GaussianBlur(lin, lin, {0, 0}, look.blur_sigma, look.blur_sigma, cv::BORDER_REPLICATE);
  if (look.exposure_time > 0) {
    const cv::Mat kernel = LineKernel(BlurVector(motion, k, look.exposure_time, look.blur_depth));
    if (kernel.rows > 1) cv::filter2D(lin, lin, -1, kernel, {-1, -1}, 0, cv::BORDER_REPLICATE);
  }
  // Shot noise (variance = signal / full well, in full-scale units) and read noise, one normal
  // draw per value.
  if (look.full_well > 0 || look.read_noise > 0) {
    TableNormal normal(seed);
    const double read = look.read_noise / 255.0,
                 inv_well = look.full_well > 0 ? 1 / look.full_well : 0;
    for (int y = 0; y < lin.rows; ++y) {
      float* row = lin.ptr<float>(y);
      for (int i = 0; i < 3 * lin.cols; ++i) {
        const double v = std::max(0.0f, row[i]);
        row[i] = static_cast<float>(v + std::sqrt(v * inv_well + read * read) * normal.Next());
      }
    }
  }
  // Tone curve and saturation back to 8 bits.
  const std::vector<float>& tone = cache.tone;
  cv::Mat img(rgb.rows, rgb.cols, CV_8UC3);
  for (int y = 0; y < lin.rows; ++y) {
    const float* in = lin.ptr<float>(y);
    uint8_t* out = img.ptr<uint8_t>(y);
    for (int x = 0; x < lin.cols; ++x) {
      float d[3];
      for (int c = 0; c < 3; ++c) {
        const float v = std::clamp(in[3 * x + c], 0.0f, 1.0f);
        d[c] = tone[static_cast<int>(v * (kToneSize - 1) + 0.5f)];
      }
      const float luma = 0.299f * d[0] + 0.587f * d[1] + 0.114f * d[2];
      for (int c = 0; c < 3; ++c) {
        const float v = luma + static_cast<float>(look.saturation) * (d[c] - luma);
        // Rounded half away from zero, as std::lround, without its library call.
        out[3 * x + c] = static_cast<uint8_t>(std::clamp(255.0f * v, 0.0f, 255.0f) + 0.5f);
      }
    }
  }
  if (look.jpeg_quality > 0) img = JpegRoundTrip(img, look.jpeg_quality);
  return img;
}

CameraLook RandomCameraLook(const CameraLook& base, uint64_t seed, CameraMotion* motion) {
  scenes::Rng rng(seed);
  CameraLook l = base;
  l.exposure_ev = base.exposure_ev + rng.Uniform(-0.8, 0.8);
  l.white_balance[0] = base.white_balance[0] * std::exp(rng.Uniform(-0.12, 0.12));
  l.white_balance[2] = base.white_balance[2] * std::exp(rng.Uniform(-0.15, 0.15));
  l.contrast = rng.Uniform(0, 0.6);
  l.saturation = rng.Uniform(0.9, 1.5);
  l.vignetting = rng.Uniform(0, 0.5);
  l.blur_sigma = rng.Uniform(0.3, 1.3);
  l.exposure_time = rng.Uniform(0.001, 0.01);
  l.full_well = std::exp(rng.Uniform(std::log(1000.0), std::log(10000.0)));
  l.read_noise = rng.Uniform(0.5, 3);
  l.jpeg_quality = static_cast<int>(rng.UniformInt(55, 97));
  if (motion) {
    // A hovering-to-cruising vehicle: body rates up to 1 rad/s, speeds up to 0.6 m/s.
    *motion = CameraMotion{};
    for (double& w : motion->angular_velocity) w = rng.Uniform(-0.6, 0.6);
    for (double& v : motion->linear_velocity) v = rng.Uniform(-0.35, 0.35);
  }
  return l;
}

cv::Mat ApplyCamera(const cv::Mat& rgb, const SensorEffectParams& params,
                    const CameraMotion& motion, const Intrinsics& k, uint64_t seed) {
  if (params.ideal) return ApplySensorEffects(rgb, params, motion, k, seed);
  return ApplySensorEffects(
      ApplyCameraLook(rgb, CameraLook{}, motion, k, seed ^ 0x5851F42D4C957F2DULL), params, motion,
      k, seed);
}

cv::Mat ApplySensorEffects(const cv::Mat& rgb, const SensorEffectParams& p,
                           const CameraMotion& motion, const Intrinsics& k, uint64_t seed) {
  if (rgb.type() != CV_8UC3)
    throw std::invalid_argument("sensor effects: expected an 8-bit RGB image (CV_8UC3), got type " +
                                std::to_string(rgb.type()));
  cv::Mat img = p.exposure_ev != 0 ? Exposure(rgb, p.exposure_ev) : rgb.clone();
  if (p.motion_blur) {
    const double exposure = p.shutter_fraction * motion.frame_interval;
    const cv::Mat kernel = LineKernel(BlurVector(motion, k, exposure, p.blur_depth));
    if (kernel.rows > 1) cv::filter2D(img, img, -1, kernel, {-1, -1}, 0, cv::BORDER_REPLICATE);
  }
  if (p.shot_noise_full_well > 0 || p.gaussian_noise > 0)
    AddNoise(&img, p.shot_noise_full_well, p.gaussian_noise, seed);
  if (p.jpeg_quality > 0) img = JpegRoundTrip(img, p.jpeg_quality);
  return img;
}

}  // namespace ffd::eval
