#include "eval/effects/image_io.h"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "common/file_io.h"

namespace ffd::eval {

cv::Mat RgbToBgrMat(const sim::Frame& frame) {
  if (frame.rgb.empty()) throw std::invalid_argument("frame has no RGB channel");
  cv::Mat rgb(frame.height(), frame.width(), CV_8UC3, const_cast<std::uint8_t*>(frame.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

cv::Mat DepthToColorMat(const sim::Frame& frame) {
  if (frame.depth.empty()) throw std::invalid_argument("frame has no depth channel");
  float max_depth = 0;
  for (float d : frame.depth) max_depth = std::max(max_depth, d);
  cv::Mat grey(frame.height(), frame.width(), CV_8UC1);
  for (int i = 0; i < frame.height() * frame.width(); ++i) {
    const float d = frame.depth[i];
    grey.data[i] =
        d > 0 ? static_cast<std::uint8_t>(255.0f * (1.0f - d / std::max(max_depth, 1e-6f))) : 0;
  }
  cv::Mat color;
  cv::applyColorMap(grey, color, cv::COLORMAP_TURBO);
  color.setTo(cv::Scalar(0, 0, 0), grey == 0);
  return color;
}

cv::Mat SegmentationToColorMat(const sim::Frame& frame) {
  if (frame.geom_id.empty()) throw std::invalid_argument("frame has no segmentation channel");
  cv::Mat color(frame.height(), frame.width(), CV_8UC3);
  for (int i = 0; i < frame.height() * frame.width(); ++i) {
    const int id = frame.geom_id[i];
    const unsigned h = id < 0 ? 0u : (static_cast<unsigned>(id) + 1u) * 2654435761u;
    cv::Vec3b& px = color.at<cv::Vec3b>(i / frame.width(), i % frame.width());
    px = id < 0 ? cv::Vec3b(0, 0, 0)
                : cv::Vec3b(64 + (h >> 8) % 192, 64 + (h >> 16) % 192, 64 + (h >> 24) % 192);
  }
  return color;
}

void WriteImageAtomic(const std::string& path, const cv::Mat& image) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (target.has_parent_path()) fs::create_directories(target.parent_path());
  std::vector<uchar> bytes;
  bool ok = false;
  try {
    ok = cv::imencode(target.extension().string(), image, bytes);
  } catch (const cv::Exception& e) {
    ok = false;
  }
  if (!ok) throw std::runtime_error(path + ": cannot encode image (unsupported extension)");
  WriteFileAtomic(path,
                  std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace ffd::eval
