#include "detector/detector.h"

#include <algorithm>
#include <chrono>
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
  const float w = static_cast<float>(width), h = static_cast<float>(height);
  std::vector<Detection> out;
  out.reserve(detections.size());
  for (Detection d : detections) {
    d.box.x0 = std::clamp(d.box.x0, 0.0f, w);
    d.box.x1 = std::clamp(d.box.x1, 0.0f, w);
    d.box.y0 = std::clamp(d.box.y0, 0.0f, h);
    d.box.y1 = std::clamp(d.box.y1, 0.0f, h);
    if (d.box.x1 > d.box.x0 && d.box.y1 > d.box.y0) out.push_back(d);
  }
  return out;
}

std::vector<Detection> ToImagePixels(std::vector<Detection> detections, int input_width,
                                     int input_height, int width, int height) {
  if (input_width != width || input_height != height) {
    const float sx = static_cast<float>(width) / static_cast<float>(input_width);
    const float sy = static_cast<float>(height) / static_cast<float>(input_height);
    for (Detection& d : detections) {
      d.box.x0 *= sx;
      d.box.x1 *= sx;
      d.box.y0 *= sy;
      d.box.y1 *= sy;
    }
  }
  return ClipToImage(std::move(detections), width, height);
}

}  // namespace ffd::detector
