#include "detector/detector.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace ffd::detector {

void ValidateImage(const Image& image, const std::string& who) {
  if (image.rgb == nullptr || image.width <= 0 || image.height <= 0) {
    throw std::invalid_argument(who + ": expected an RGB image with pixels, got " +
                                std::to_string(image.width) + "x" + std::to_string(image.height) +
                                (image.rgb == nullptr ? " without data" : ""));
  }
  if (image.stride != 0 && image.stride < image.width * 3) {
    throw std::invalid_argument(who + ": row stride " + std::to_string(image.stride) +
                                " bytes is below width * 3 = " + std::to_string(image.width * 3));
  }
}

Detector::~Detector() = default;

std::vector<Detection> Detector::Detect(const Image& image) {
  const auto start = std::chrono::steady_clock::now();
  ValidateImage(image, "detector '" + name() + "'");
  std::vector<Detection> detections = DetectImpl(image);
  last_latency_ms_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return detections;
}

std::vector<Detection> ClipToImage(std::vector<Detection> detections, int width, int height) {
  const double w = width, h = height;
  std::vector<Detection> out;
  out.reserve(detections.size());
  for (Detection d : detections) {
    d.box.x0 = std::clamp(d.box.x0, 0.0, w);
    d.box.x1 = std::clamp(d.box.x1, 0.0, w);
    d.box.y0 = std::clamp(d.box.y0, 0.0, h);
    d.box.y1 = std::clamp(d.box.y1, 0.0, h);
    if (d.box.x1 > d.box.x0 && d.box.y1 > d.box.y0) out.push_back(d);
  }
  return out;
}

Letterbox FitLetterbox(int width, int height, int input_width, int input_height) {
  Letterbox fit{width, height, input_width, input_height, input_width, input_height, 0, 0};
  if (fit.identity()) return fit;
  const double scale = std::min(static_cast<double>(input_width) / width,
                                static_cast<double>(input_height) / height);
  fit.scaled_width = std::clamp(static_cast<int>(std::lround(width * scale)), 1, input_width);
  fit.scaled_height = std::clamp(static_cast<int>(std::lround(height * scale)), 1, input_height);
  fit.offset_x = (input_width - fit.scaled_width) / 2;
  fit.offset_y = (input_height - fit.scaled_height) / 2;
  return fit;
}

std::vector<Detection> FromLetterbox(std::vector<Detection> detections, const Letterbox& fit) {
  if (!fit.identity()) {
    const float sx = static_cast<float>(fit.scale_x()), sy = static_cast<float>(fit.scale_y());
    for (Detection& d : detections) {
      BoxF b = d.box.Cast<float>();  // in the network's float, exact: its boxes are float
      b.x0 = (b.x0 - static_cast<float>(fit.offset_x)) / sx;
      b.x1 = (b.x1 - static_cast<float>(fit.offset_x)) / sx;
      b.y0 = (b.y0 - static_cast<float>(fit.offset_y)) / sy;
      b.y1 = (b.y1 - static_cast<float>(fit.offset_y)) / sy;
      d.box = b.Cast<double>();
    }
  }
  return ClipToImage(std::move(detections), fit.width, fit.height);
}

}  // namespace ffd::detector
