// Ground truth and detections as the detection metrics see them: the base's Box (common/box.h,
// x0 y0 x1 y1 in pixels) with the image and category COCO files attach; COCO's x y w h appears
// only in eval/metrics/coco_io.h.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/box.h"

namespace ffd::eval {

// One ground-truth object of one image.
struct GroundTruthBox {
  int64_t id = 0;  // unique per dataset; only reported, never used for matching
  int64_t image_id = 0;
  int64_t category_id = 1;
  Box bbox;
  std::optional<double> area;  // pixels^2 for the size buckets (COCO: the annotation's "area",
                               // which is the mask area); absent: the box area
  bool iscrowd = false;        // a crowd region: matched by any number of detections, never counted
  bool ignore = false;  // neither rewarded nor penalised (see EvalParams::honour_ignore_flag)
  std::optional<double> visible_fraction;  // [0, 1], visible pixels / full silhouette
  std::optional<double> distance_m;        // camera to object, m

  double BucketArea() const { return area ? *area : bbox.Area(); }
};

// One scored detection of one image (a COCO results entry).
struct Detection {
  int64_t image_id = 0;
  int64_t category_id = 1;
  Box bbox;
  double score = 0;  // higher is more confident; >= 0
};

// One camera frame evaluated in the loop: the ground truth labelled from segmentation and what the
// detector returned. image_id fields are ignored; experiments pool frames under ImageId()
// (eval/experiment/episode_record.h).
struct FrameRecord {
  int64_t frame = 0;  // index within the episode
  double time = 0;    // s, simulated
  std::vector<GroundTruthBox> gt;
  std::vector<Detection> detections;
};

// Throw std::invalid_argument naming `where` and the bad value when a box is not finite or has a
// negative width or height, a score is NaN/infinite/negative, or an area is NaN/negative.
void ValidateGroundTruth(const GroundTruthBox& gt, const std::string& where);
void ValidateDetection(const Detection& dt, const std::string& where);

}  // namespace ffd::eval
