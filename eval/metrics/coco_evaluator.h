// COCO-style average precision for boxes, computed exactly as pycocotools' COCOeval
// (evaluateImg + accumulate, iouType "bbox"), fed one image at a time.
//
// Per image and category: detections sorted by score, highest first, ties in input order (numpy's
// stable mergesort), and cut to max_dets[2]; ground truth sorted with ignored ones last (stable).
// Per IoU threshold t, each detection in score order takes the ground truth of highest IoU >= t
// among those not yet taken (crowd regions can be taken any number of times), preferring counted
// ground truth: an ignored one is only taken when no counted one qualifies; among equal IoUs the
// later ground truth wins. Crowd IoU divides by the detection's area.
// Per bucket, ground truth is ignored when crowd, flagged ignore, or outside the bucket; a
// detection matched to ignored ground truth is ignored, and in area buckets an unmatched detection
// whose own area is outside the bucket is ignored too. Visible-fraction and distance bins use the
// same rule on ground truth, but detections have no visibility or distance, so an unmatched
// detection is a false positive in every such bin (as Caltech/CityPersons occlusion subsets do).
// Ground truth without the attribute is ignored in every bin of that attribute.
//
// Accumulation concatenates images in ascending image id order (COCOeval sorts imgIds), sorts all
// detections of a category by score (stable), and turns cumulative TP/FP into precision made
// monotone from the right, sampled at each recall threshold with searchsorted(side='left');
// categories or buckets without counted ground truth give -1.
//
// Differences from pycocotools, documented on purpose: pycocotools reads boxes as x y w h and
// computes the detection area as w*h; this code holds x0 y0 x1 y1 and computes (x1-x0)*(y1-y0),
// which can differ in the last bit for non-integer coordinates (a match flips only if an IoU lies
// within ~1e-16 of a threshold). COCOeval treats a matched ground truth whose id is 0 as
// unmatched; this code does not look at ids.
#pragma once

#include <cstdint>
#include <map>
#include <unordered_set>
#include <vector>

#include "eval/metrics/coco_params.h"
#include "eval/metrics/detection_types.h"

namespace ffd::eval {

// COCOeval's self.eval arrays plus the counts behind them.
struct EvalResult {
  EvalParams params;
  std::vector<Bucket> buckets;        // A: params.AllBuckets()
  std::vector<int64_t> category_ids;  // K, ascending
  int64_t num_images = 0;             // images added (with or without boxes)
  std::vector<double> precision;      // [T, R, K, A, M], -1 where absent
  std::vector<double> recall;         // [T, K, A, M], -1 where absent
  std::vector<int64_t> num_gt;        // [K, A] counted (not ignored) ground truth
  std::vector<int64_t> num_dt;        // [K] detections kept after the per-image max_dets[2] cut

  int T() const { return static_cast<int>(params.iou_thresholds.size()); }
  int R() const { return static_cast<int>(params.recall_thresholds.size()); }
  int K() const { return static_cast<int>(category_ids.size()); }
  int A() const { return static_cast<int>(buckets.size()); }
  int M() const { return static_cast<int>(params.max_dets.size()); }
  double Precision(int t, int r, int k, int a, int m) const {
    return precision[(((static_cast<size_t>(t) * R() + r) * K() + k) * A() + a) * M() + m];
  }
  double Recall(int t, int k, int a, int m) const {
    return recall[((static_cast<size_t>(t) * K() + k) * A() + a) * M() + m];
  }
  int64_t NumGt(int k, int a) const { return num_gt[static_cast<size_t>(k) * A() + a]; }
  // Index of the bucket named `name`, -1 if none.
  int BucketIndex(const std::string& name) const;
};

class Evaluator {
 public:
  // Throws std::invalid_argument when `params` fail EvalParams::Validate().
  explicit Evaluator(EvalParams params = {});

  // Evaluates one image: its ground truth and its detections (every entry's image_id must be
  // `image_id`; either list may be empty). Throws std::invalid_argument, leaving the evaluator
  // unchanged, on a repeated image id, a mismatched image_id, or a bad box/score/area.
  void AddFrame(int64_t image_id, const std::vector<GroundTruthBox>& gt,
                const std::vector<Detection>& detections);

  // Precision and recall over every image added so far (COCOeval.accumulate()).
  EvalResult Evaluate() const;

  const EvalParams& params() const { return params_; }
  int64_t num_images() const { return static_cast<int64_t>(image_ids_.size()); }

 private:
  // One image's kept detections of one category: entries [begin, begin + count) of the arrays.
  struct Segment {
    int64_t image_id;
    uint32_t begin, count;
  };
  struct CategoryState {
    std::vector<double> scores;   // per kept detection, in per-image score order
    std::vector<uint32_t> marks;  // [detection, A]: bit t = TP at threshold t, bit 16+t = ignored
    std::vector<Segment> segments;
    std::vector<int64_t> num_gt;  // [A]
  };

  void AddImageCategory(int64_t image_id, int64_t category_id,
                        const std::vector<const GroundTruthBox*>& gt,
                        const std::vector<const Detection*>& detections);

  EvalParams params_;
  std::vector<Bucket> buckets_;
  std::vector<int64_t> wanted_categories_;  // sorted params_.category_ids
  std::map<int64_t, CategoryState> categories_;
  std::unordered_set<int64_t> image_ids_;
};

}  // namespace ffd::eval
