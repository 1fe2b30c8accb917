// The colour baseline many harvesting systems use: HSV thresholds for fruit hues against foliage,
// morphological opening and closing, connected components with their statistics, and an area
// filter. Each remaining component is one detection with its bounding box; no NMS (components do
// not overlap). OpenCV only.
#ifndef FFD_DETECTOR_COLOR_DETECTOR_H_
#define FFD_DETECTOR_COLOR_DETECTOR_H_

#include <string>
#include <vector>

#include "detector/detector.h"

namespace ffd::detector {

// A range of hues in OpenCV's 8-bit HSV (H in [0, 180), i.e. degrees / 2; S, V in [0, 255]).
struct HueBand {
  std::string name;
  int hue_min = 0;  // inclusive
  int hue_max = 0;  // inclusive, >= hue_min (red wraps around 0: two bands)
  int saturation_min = 0;
  int value_min = 0;
};

// Pale yellow-green apples (hue 70-90 deg) overlap sunlit foliage: not in the defaults, add it
// to ColorDetectorConfig::bands for green cultivars in scenes with dark foliage.
inline HueBand GreenAppleBand() { return {"green_apple", 35, 45, 90, 80}; }

struct ColorDetectorConfig {
  // Fruit hues. Foliage (hue ~40-85, i.e. 80-170 deg) and bark (low saturation) fall outside.
  std::vector<HueBand> bands{
      {"red_low", 0, 10, 100, 60},      // red apples, tomatoes, strawberries: 0-20 deg
      {"red_high", 170, 179, 100, 60},  // red wrapping past 340 deg
      {"yellow", 15, 34, 100, 80},      // orange, yellow: 30-68 deg
  };
  int open_px = 3;       // opening kernel (ellipse) diameter: removes speckle; 0 or 1 disables
  int close_px = 5;      // closing kernel diameter: fills specular highlights and stems; 0 or 1 off
  int min_area_px = 30;  // components smaller than this (px) are dropped
  double max_area_fraction = 0.25;  // components larger than this fraction of the image are dropped
  // score = fill_weight * min(1, fill / (pi/4)) + (1 - fill_weight) * mean saturation / 255,
  // with fill = component pixels / box area (a full disc fills pi/4 of its box).
  double fill_weight = 0.5;

  // Throws std::invalid_argument naming the field and its value when out of range.
  void Validate() const;
};

class ColorDetector : public Detector {
 public:
  explicit ColorDetector(ColorDetectorConfig config = {}, float score_threshold = 0.0f);

  std::string name() const override { return "color"; }
  const ColorDetectorConfig& config() const { return config_; }

 protected:
  std::vector<Detection> DetectImpl(const Image& image) override;

 private:
  ColorDetectorConfig config_;
  float score_threshold_;
};

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_COLOR_DETECTOR_H_
