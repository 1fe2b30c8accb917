#include "eval/metrics/coco_params.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace ffd::eval {
namespace {

// numpy.linspace(start, stop, num, endpoint=True): y = arange(num) * ((stop - start) / (num - 1))
// + start, then y[-1] = stop. Reproduced operation by operation so thresholds compare equal.
std::vector<double> NumpyLinspace(double start, double stop, int num) {
  std::vector<double> y(num);
  const double step = (stop - start) / (num - 1);
  for (int i = 0; i < num; ++i) y[i] = static_cast<double>(i) * step + start;
  y[num - 1] = stop;
  return y;
}

std::string FormatNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", value);
  return text;
}

std::string JoinNumbers(const std::vector<double>& values) {
  std::string text;
  for (double v : values) text += (text.empty() ? "" : ", ") + FormatNumber(v);
  return "{" + text + "}";
}

}  // namespace

std::string AttributeName(BucketAttribute attribute) {
  switch (attribute) {
    case BucketAttribute::kArea:
      return "area";
    case BucketAttribute::kVisibleFraction:
      return "visible_fraction";
    case BucketAttribute::kDistance:
      return "distance_m";
  }
  return "?";
}

std::string Bucket::IntervalString() const {
  return std::string(lo_closed ? "[" : "(") + FormatNumber(lo) + ", " + FormatNumber(hi) +
         (hi_closed ? "]" : ")");
}

std::vector<Bucket> AreaBuckets(SizePreset preset) {
  constexpr double kMax = 1e5 * 1e5;  // COCOeval's 1e5**2
  using A = BucketAttribute;
  if (preset == SizePreset::kCoco) {
    return {{"all", A::kArea, 0, kMax, true, true},
            {"small", A::kArea, 0, 32.0 * 32.0, true, true},
            {"medium", A::kArea, 32.0 * 32.0, 96.0 * 96.0, true, true},
            {"large", A::kArea, 96.0 * 96.0, kMax, true, true}};
  }
  return {{"all", A::kArea, 0, kMax, true, true},
          {"small", A::kArea, 0, 10.0 * 10.0, true, true},
          {"medium", A::kArea, 10.0 * 10.0, 30.0 * 30.0, false, true},
          {"large", A::kArea, 30.0 * 30.0, kMax, false, true}};
}

SizePreset ParseSizePreset(const std::string& name) {
  if (name == "paper") return SizePreset::kPaper;
  if (name == "coco") return SizePreset::kCoco;
  throw std::invalid_argument("unknown size preset '" + name + "'; valid: coco, paper");
}

std::vector<Bucket> AttributeBins(BucketAttribute attribute, const std::vector<double>& edges) {
  std::vector<Bucket> bins;
  const std::string prefix = attribute == BucketAttribute::kDistance ? "dist" : "vis";
  for (size_t i = 0; i + 1 < edges.size(); ++i) {
    const bool last = i + 2 == edges.size();
    Bucket bin{"", attribute, edges[i], edges[i + 1], true, last};
    bin.name = prefix + bin.IntervalString();
    bins.push_back(bin);
  }
  return bins;
}

std::vector<double> CocoIouThresholds() { return NumpyLinspace(0.5, 0.95, 10); }
std::vector<double> CocoRecallThresholds() { return NumpyLinspace(0.0, 1.0, 101); }

std::vector<Bucket> EvalParams::AllBuckets() const {
  std::vector<Bucket> buckets = area_buckets;
  for (const auto& b : AttributeBins(BucketAttribute::kVisibleFraction, visible_fraction_edges))
    buckets.push_back(b);
  for (const auto& b : AttributeBins(BucketAttribute::kDistance, distance_edges_m))
    buckets.push_back(b);
  return buckets;
}

void EvalParams::Validate() const {
  auto ascending = [](const std::vector<double>& v) {
    for (size_t i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i]) || (i > 0 && v[i] <= v[i - 1])) return false;
    }
    return true;
  };
  if (iou_thresholds.empty() || iou_thresholds.size() > 16 || !ascending(iou_thresholds) ||
      iou_thresholds.front() < 0 || iou_thresholds.back() > 1) {
    throw std::invalid_argument("iou_thresholds must be 1 to 16 ascending values in [0, 1], got " +
                                JoinNumbers(iou_thresholds));
  }
  if (recall_thresholds.empty() || !ascending(recall_thresholds) || recall_thresholds.front() < 0 ||
      recall_thresholds.back() > 1) {
    throw std::invalid_argument("recall_thresholds must be ascending values in [0, 1], got " +
                                JoinNumbers(recall_thresholds));
  }
  const bool max_dets_ok = max_dets.size() == 3 && max_dets[0] > 0 && max_dets[0] < max_dets[1] &&
                           max_dets[1] < max_dets[2];
  if (!max_dets_ok) {
    std::ostringstream text;
    for (size_t i = 0; i < max_dets.size(); ++i) text << (i ? ", " : "") << max_dets[i];
    throw std::invalid_argument(
        "max_dets must be 3 ascending positive values (COCOeval's summary reads max_dets[0], [1] "
        "and "
        "[2]), got {" +
        text.str() + "}");
  }
  if (area_buckets.empty()) throw std::invalid_argument("area_buckets must not be empty");
  for (const auto& b : area_buckets) {
    if (b.attribute != BucketAttribute::kArea || !(b.lo <= b.hi)) {
      throw std::invalid_argument("area bucket '" + b.name +
                                  "' must be an area interval with lo <= hi, got " +
                                  AttributeName(b.attribute) + " " + b.IntervalString());
    }
  }
  if (visible_fraction_edges.size() == 1 || !ascending(visible_fraction_edges)) {
    throw std::invalid_argument(
        "visible_fraction_edges must be empty or >= 2 ascending values, got " +
        JoinNumbers(visible_fraction_edges));
  }
  if (distance_edges_m.size() == 1 || !ascending(distance_edges_m)) {
    throw std::invalid_argument("distance_edges_m must be empty or >= 2 ascending values, got " +
                                JoinNumbers(distance_edges_m));
  }
}

}  // namespace ffd::eval
