#include "eval/metrics/detection_types.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ffd::eval {
namespace {

void ValidateBox(const Box& box, const std::string& where) {
  const bool finite = std::isfinite(box.x0) && std::isfinite(box.y0) && std::isfinite(box.x1) &&
                      std::isfinite(box.y1);
  if (!finite || box.Width() < 0 || box.Height() < 0) {
    std::ostringstream text;
    text.precision(17);
    text << where << ": bbox must be finite with width and height >= 0, got x0 " << box.x0 << " y0 "
         << box.y0 << " x1 " << box.x1 << " y1 " << box.y1 << " (width " << box.Width()
         << ", height " << box.Height() << ")";
    throw std::invalid_argument(text.str());
  }
}

}  // namespace

void ValidateGroundTruth(const GroundTruthBox& gt, const std::string& where) {
  ValidateBox(gt.bbox, where);
  auto check = [&](const char* name, const std::optional<double>& value, double lo, double hi) {
    if (value && !(*value >= lo && *value <= hi)) {
      std::ostringstream text;
      text.precision(17);
      text << where << ": " << name << " must be in [" << lo << ", " << hi << "], got " << *value;
      throw std::invalid_argument(text.str());
    }
  };
  check("area", gt.area, 0, HUGE_VAL);
  check("visible_fraction", gt.visible_fraction, 0, 1);
  check("distance_m", gt.distance_m, 0, HUGE_VAL);
  if (gt.area && !std::isfinite(*gt.area))
    throw std::invalid_argument(where + ": area must be finite, got inf");
  if (gt.distance_m && !std::isfinite(*gt.distance_m)) {
    throw std::invalid_argument(where + ": distance_m must be finite, got inf");
  }
}

void ValidateDetection(const Detection& dt, const std::string& where) {
  ValidateBox(dt.bbox, where);
  if (!std::isfinite(dt.score) || dt.score < 0) {
    std::ostringstream text;
    text.precision(17);
    text << where << ": score must be finite and >= 0, got " << dt.score;
    throw std::invalid_argument(text.str());
  }
}

}  // namespace ffd::eval
