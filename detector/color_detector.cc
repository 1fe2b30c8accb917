#include "detector/color_detector.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ffd::detector {
namespace {

constexpr double kDiscFill = 0.7853981633974483;  // pi / 4: a disc's share of its bounding box

void Check(bool ok, const std::string& field, const std::string& value, const std::string& valid) {
  if (!ok) {
    throw std::invalid_argument("ColorDetectorConfig: " + field + " = " + value + ", expected " +
                                valid);
  }
}

cv::Mat Kernel(int diameter) {
  return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(diameter, diameter));
}

}  // namespace

void ColorDetectorConfig::Validate() const {
  Check(!bands.empty(), "bands", "[]", "at least one hue band");
  for (const HueBand& b : bands) {
    const std::string f = "bands['" + b.name + "'].";
    Check(b.hue_min >= 0 && b.hue_min <= 179, f + "hue_min", std::to_string(b.hue_min), "0..179");
    Check(b.hue_max >= b.hue_min && b.hue_max <= 179, f + "hue_max", std::to_string(b.hue_max),
          std::to_string(b.hue_min) + "..179");
    Check(b.saturation_min >= 0 && b.saturation_min <= 255, f + "saturation_min",
          std::to_string(b.saturation_min), "0..255");
    Check(b.value_min >= 0 && b.value_min <= 255, f + "value_min", std::to_string(b.value_min),
          "0..255");
  }
  Check(open_px >= 0 && open_px <= 64, "open_px", std::to_string(open_px), "0..64");
  Check(close_px >= 0 && close_px <= 64, "close_px", std::to_string(close_px), "0..64");
  Check(min_area_px >= 1, "min_area_px", std::to_string(min_area_px), ">= 1");
  Check(max_area_fraction > 0 && max_area_fraction <= 1, "max_area_fraction",
        std::to_string(max_area_fraction), "(0, 1]");
  Check(fill_weight >= 0 && fill_weight <= 1, "fill_weight", std::to_string(fill_weight), "[0, 1]");
}

ColorDetector::ColorDetector(ColorDetectorConfig config, float score_threshold)
    : config_(std::move(config)), score_threshold_(score_threshold) {
  config_.Validate();
}

std::vector<Detection> ColorDetector::DetectImpl(const Image& image) {
  // OpenCV views of the caller's pixels (not written).
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.rgb),
                    static_cast<size_t>(image.RowBytes()));
  cv::Mat hsv;
  cv::cvtColor(rgb, hsv, cv::COLOR_RGB2HSV);  // H in [0, 180)

  // Fruit mask: the union of the hue bands.
  cv::Mat mask = cv::Mat::zeros(image.height, image.width, CV_8U), band_mask;
  for (const HueBand& b : config_.bands) {
    cv::inRange(hsv, cv::Scalar(b.hue_min, b.saturation_min, b.value_min),
                cv::Scalar(b.hue_max, 255, 255), band_mask);
    mask |= band_mask;
  }
  if (config_.open_px > 1) cv::morphologyEx(mask, mask, cv::MORPH_OPEN, Kernel(config_.open_px));
  if (config_.close_px > 1) {
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, Kernel(config_.close_px));
  }

  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  // Mean saturation per component, one pass over the image.
  std::vector<double> saturation_sum(static_cast<size_t>(n), 0.0);
  for (int y = 0; y < image.height; ++y) {
    const int32_t* label_row = labels.ptr<int32_t>(y);
    const cv::Vec3b* hsv_row = hsv.ptr<cv::Vec3b>(y);
    for (int x = 0; x < image.width; ++x) {
      if (label_row[x] > 0) saturation_sum[static_cast<size_t>(label_row[x])] += hsv_row[x][1];
    }
  }

  const double max_area = config_.max_area_fraction * image.width * image.height;
  std::vector<Detection> detections;
  for (int i = 1; i < n; ++i) {  // 0 is the background
    const int area = stats.at<int32_t>(i, cv::CC_STAT_AREA);
    if (area < config_.min_area_px || area > max_area) continue;
    const int left = stats.at<int32_t>(i, cv::CC_STAT_LEFT);
    const int top = stats.at<int32_t>(i, cv::CC_STAT_TOP);
    const int width = stats.at<int32_t>(i, cv::CC_STAT_WIDTH);
    const int height = stats.at<int32_t>(i, cv::CC_STAT_HEIGHT);
    const double fill = static_cast<double>(area) / (static_cast<double>(width) * height);
    const double saturation = saturation_sum[static_cast<size_t>(i)] / area / 255.0;
    const double score = config_.fill_weight * std::min(1.0, fill / kDiscFill) +
                         (1.0 - config_.fill_weight) * saturation;
    if (score < score_threshold_) continue;
    // Pixel x covers [x, x + 1): the box of columns left..left+width-1 ends at left + width.
    Detection d;
    d.box = {static_cast<float>(left), static_cast<float>(top), static_cast<float>(left + width),
             static_cast<float>(top + height)};
    d.score = static_cast<float>(std::clamp(score, 0.0, 1.0));
    detections.push_back(d);
  }
  return detections;
}

}  // namespace ffd::detector
