#include "eval/metrics/duplicate_rate.h"

#include <algorithm>
#include <map>

namespace ffd::eval {
namespace {

double Iou(const Box& a, const Box& b) {
  const double w = std::min(a.x1, b.x1) - std::max(a.x0, b.x0);
  const double h = std::min(a.y1, b.y1) - std::max(a.y0, b.y0);
  if (w <= 0 || h <= 0) return 0;
  const double inter = w * h;
  return inter / (a.Area() + b.Area() - inter);
}

}  // namespace

DuplicateCount CountDuplicates(const CocoGroundTruth& gt, const std::vector<Detection>& detections,
                               double min_score) {
  std::map<int64_t, std::vector<const GroundTruthBox*>> truth;
  for (const GroundTruthBox& g : gt.annotations)
    if (!g.iscrowd) truth[g.image_id].push_back(&g);
  std::map<int64_t, std::vector<const Detection*>> by_image;
  for (const Detection& d : detections)
    if (d.score >= min_score) by_image[d.image_id].push_back(&d);
  DuplicateCount count;
  count.min_score = min_score;
  for (auto& [image, dets] : by_image) {
    std::stable_sort(dets.begin(), dets.end(),
                     [](const Detection* a, const Detection* b) { return a->score > b->score; });
    const std::vector<const GroundTruthBox*>& fruit = truth[image];
    std::vector<bool> taken(fruit.size(), false);
    for (const Detection* d : dets) {
      ++count.detections;
      int best_free = -1, best_any = -1;
      double iou_free = 0.5, iou_any = 0.5;
      for (size_t k = 0; k < fruit.size(); ++k) {
        const double iou = Iou(d->bbox, fruit[k]->bbox);
        if (iou >= iou_any) iou_any = iou, best_any = static_cast<int>(k);
        if (!taken[k] && iou >= iou_free) iou_free = iou, best_free = static_cast<int>(k);
      }
      if (best_free >= 0) {
        taken[static_cast<size_t>(best_free)] = true;
      } else if (best_any >= 0) {
        ++count.duplicates;
      }
    }
  }
  return count;
}

}  // namespace ffd::eval
