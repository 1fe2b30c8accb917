// How often a detector boxes one fruit twice (FFD has no NMS, so duplicates reach the tracker):
// per image, detections in descending score are matched greedily to ground truth at IoU >= 0.5,
// each fruit at most once; a detection whose best overlap is a fruit already taken by a
// higher-scored detection is a duplicate.
#pragma once

#include <vector>

#include "eval/metrics/coco_io.h"

namespace ffd::eval {

struct DuplicateCount {
  double min_score = 0;
  int64_t detections = 0;  // with score >= min_score
  int64_t duplicates = 0;
  double Rate() const { return detections ? static_cast<double>(duplicates) / detections : 0; }
};

DuplicateCount CountDuplicates(const CocoGroundTruth& gt, const std::vector<Detection>& detections,
                               double min_score);

}  // namespace ffd::eval
