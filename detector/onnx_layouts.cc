#include "detector/onnx_layouts.h"

#include <algorithm>
#include <stdexcept>

#include "detector/box_codec.h"

namespace ffd::detector {
namespace {

Box FromCentre(float cx, float cy, float w, float h) {
  return {cx - 0.5f * w, cy - 0.5f * h, cx + 0.5f * w, cy + 0.5f * h};
}

// Score of one box over its classes: the best one, or class `class_index` only.
// `at(k)` is class k's probability.
template <typename At>
float ClassScore(At at, int classes, int class_index) {
  if (class_index >= 0) return class_index < classes ? at(class_index) : 0.f;
  float best = 0.f;
  for (int k = 0; k < classes; ++k) best = std::max(best, at(k));
  return best;
}

}  // namespace

OutputLayout ParseOutputLayout(const std::string& name) {
  if (name == "ffd") return OutputLayout::kFfd;
  if (name == "yolov5") return OutputLayout::kYolov5;
  if (name == "yolov8") return OutputLayout::kYolov8;
  throw std::invalid_argument("unknown output layout '" + name + "'; expected ffd, yolov5, yolov8");
}

std::string OutputLayoutName(OutputLayout layout) {
  switch (layout) {
    case OutputLayout::kFfd:
      return "ffd";
    case OutputLayout::kYolov5:
      return "yolov5";
    case OutputLayout::kYolov8:
      return "yolov8";
  }
  return "?";
}

std::vector<Detection> DecodeFfdOutputs(const float* scores, const float* boxes, int count,
                                        float threshold) {
  std::vector<Detection> out;
  for (int i = 0; i < count; ++i) {
    if (!(scores[i] >= threshold)) continue;
    const float* b = boxes + 4 * i;
    out.push_back({{b[0], b[1], b[2], b[3]}, scores[i]});
  }
  return out;
}

std::vector<Detection> DecodeYolov5(const float* data, int rows, int row_size, int class_index,
                                    float threshold) {
  std::vector<Detection> out;
  const int classes = row_size - 5;
  for (int i = 0; i < rows; ++i) {
    const float* r = data + static_cast<size_t>(i) * row_size;
    const float score =
        r[4] *
        (classes > 0 ? ClassScore([r](int k) { return r[5 + k]; }, classes, class_index) : 1.f);
    if (!(score >= threshold)) continue;
    out.push_back({FromCentre(r[0], r[1], r[2], r[3]), score});
  }
  return out;
}

std::vector<Detection> DecodeYolov8(const float* data, int channels, int count, int class_index,
                                    float threshold) {
  std::vector<Detection> out;
  const int classes = channels - 4;
  auto at = [data, count](int c, int i) { return data[static_cast<size_t>(c) * count + i]; };
  for (int i = 0; i < count; ++i) {
    const float score = ClassScore([&](int k) { return at(4 + k, i); }, classes, class_index);
    if (!(score >= threshold)) continue;
    out.push_back({FromCentre(at(0, i), at(1, i), at(2, i), at(3, i)), score});
  }
  return out;
}

std::vector<Detection> SuppressOverlaps(std::vector<Detection> detections, float iou) {
  std::stable_sort(detections.begin(), detections.end(),
                   [](const Detection& a, const Detection& b) { return a.score > b.score; });
  std::vector<Detection> kept;
  for (const Detection& d : detections) {
    bool overlaps = false;
    for (const Detection& k : kept) {
      if (IoU(d.box.Cast<float>(), k.box.Cast<float>()) > iou) {  // as before: float
        overlaps = true;
        break;
      }
    }
    if (!overlaps) kept.push_back(d);
  }
  return kept;
}

}  // namespace ffd::detector
