// COCOeval.summarize() for boxes (the 12 numbers and their text) and the testbed's breakdowns.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "eval/metrics/coco_evaluator.h"

namespace ffd::eval {

// One line of the summary: what it averages and the value (-1 when nothing to average).
struct SummaryLine {
  std::string key;        // "AP", "AP50", "AP75", "AP_S", "AP_M", "AP_L", "AR1", "AR10", "AR100"
                          // (AR at max_dets[2]: "AR" + value), "AR_S", "AR_M", "AR_L"
  bool precision = true;  // AP (true) or AR
  std::optional<double> iou;  // one threshold, or all of them
  std::string bucket;         // "all", "small", "medium", "large"
  int max_dets = 100;
  double value = -1;
};

// COCOeval._summarize(): mean of the entries > -1 (numpy's pairwise summation, in numpy's element
// order) over the thresholds selected by `iou` (exact equality, all when absent), every category,
// the bucket named `bucket` and the max_dets equal to `max_dets`; -1 when none.
double SummarizeAverage(const EvalResult& result, bool precision, std::optional<double> iou,
                        const std::string& bucket, int max_dets);

// The 12 lines in COCOeval's order (stats[0..11]). AP uses max_dets[2], or 100 when
// params.headline_max_dets_100 (COCOeval's hard-coded default).
std::vector<SummaryLine> Summarize(const EvalResult& result);

// One line exactly as COCOeval prints it, e.g.
// " Average Precision  (AP) @[ IoU=0.50:0.95 | area=   all | maxDets=100 ] = 0.378".
std::string FormatSummaryLine(const EvalResult& result, const SummaryLine& line);
// All lines, each ending in '\n'.
std::string FormatSummary(const EvalResult& result, const std::vector<SummaryLine>& lines);

// AP of one category (index k) over all thresholds at bucket `a` and max_dets index `m`; -1 absent.
double CategoryAp(const EvalResult& result, int k, int a, int m);

// AP@[.5:.95], AP50 and AR per bin of one attribute (visible fraction, distance; area works too),
// at max_dets[2], averaged over categories as the summary does.
struct BinScore {
  std::string name;      // bucket name
  std::string interval;  // "[0.25, 0.5)"
  int64_t num_gt = 0;    // counted ground truth, all categories
  double ap = -1, ap50 = -1, ar = -1;
};
std::vector<BinScore> Breakdown(const EvalResult& result, BucketAttribute attribute);

// numpy's pairwise summation of a contiguous float64 array (np.add.reduce), bit for bit.
double NumpyPairwiseSum(const double* values, size_t n);

}  // namespace ffd::eval
