// Parameters of the COCO-style detection evaluation (pycocotools' COCOeval.Params for iouType
// "bbox"), the size presets, and the attribute bins the testbed adds.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ffd::eval {

// What a bucket filters ground truth (and, for kArea, unmatched detections) on.
enum class BucketAttribute { kArea, kVisibleFraction, kDistance };
std::string AttributeName(BucketAttribute attribute);  // "area", "visible_fraction", "distance_m"

// A closed, open or half-open interval on one attribute, e.g. area in (10^2, 30^2].
struct Bucket {
  std::string name;  // "all", "small", "medium", "large", "vis[0.25,0.50)", ...
  BucketAttribute attribute = BucketAttribute::kArea;
  double lo = 0, hi = 0;
  bool lo_closed = true, hi_closed = true;

  bool Contains(double value) const {
    return (lo_closed ? value >= lo : value > lo) && (hi_closed ? value <= hi : value < hi);
  }
  std::string IntervalString() const;  // "[0, 1024]", "(100, 900]"
};

// Size presets. Both have the bucket "all" = [0, 1e10] (COCOeval's [0, 1e5^2]).
//  kCoco: small [0, 32^2], medium [32^2, 96^2], large [96^2, 1e10], all closed, exactly as
//         COCOeval tests `area < lo or area > hi`: an object of area exactly 1024 counts as small
//         AND medium, one of exactly 9216 as medium AND large.
//  kPaper: small [0, 10^2], medium (10^2, 30^2], large (30^2, 1e10]: the paper's "up to 10^2",
//         "above 10^2 up to 30^2", "above 30^2"; every area falls in exactly one bucket.
enum class SizePreset { kPaper, kCoco };
std::vector<Bucket> AreaBuckets(SizePreset preset);
// "paper" or "coco"; throws std::invalid_argument listing the valid names.
SizePreset ParseSizePreset(const std::string& name);

// Bins [e0, e1), [e1, e2), ..., [e_{n-1}, e_n] (the last closed) on a ground-truth attribute.
std::vector<Bucket> AttributeBins(BucketAttribute attribute, const std::vector<double>& edges);

// np.linspace(.5, .95, 10) and np.linspace(0, 1, 101), bit for bit as numpy computes them.
std::vector<double> CocoIouThresholds();
std::vector<double> CocoRecallThresholds();

struct EvalParams {
  std::vector<double> iou_thresholds = CocoIouThresholds();  // ascending, at most 16
  std::vector<double> recall_thresholds = CocoRecallThresholds();
  // Detections kept per image and category, ascending; exactly three values because the summary
  // reads AR@max_dets[0], AR@max_dets[1] and everything else @max_dets[2] (COCOeval's layout).
  std::vector<int> max_dets = {1, 10, 100};
  std::vector<Bucket> area_buckets = AreaBuckets(SizePreset::kPaper);
  // Occlusion and distance breakdowns; empty edges disable a breakdown.
  std::vector<double> visible_fraction_edges = {0.0, 0.25, 0.5, 0.75, 1.0};
  std::vector<double> distance_edges_m = {0.0, 1.0, 2.0, 4.0, 1e9};
  // COCOeval.summarize() hard-codes maxDets=100 in its first line (AP@[.5:.95]); true reproduces
  // that (and its -1 when 100 is not in max_dets); false uses max_dets[2] like the other lines.
  bool headline_max_dets_100 = false;
  // COCOeval overwrites a ground truth's "ignore" with its "iscrowd"; false reproduces that, true
  // (the default) also ignores ground truth marked ignore.
  bool honour_ignore_flag = true;
  // Categories to evaluate (sorted on use); empty: every category seen in ground truth or
  // detections (a category without ground truth reports -1, as in COCOeval).
  std::vector<int64_t> category_ids;

  // Every bucket in evaluation order: area buckets, then visible-fraction bins, then distance bins.
  std::vector<Bucket> AllBuckets() const;
  // Throws std::invalid_argument naming the field, the expectation and the value.
  void Validate() const;
};

}  // namespace ffd::eval
