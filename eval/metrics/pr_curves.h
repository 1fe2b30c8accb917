// Precision-recall curves of an evaluation: COCOeval's interpolated precision at each recall
// threshold, one curve per IoU threshold, for the bucket "all" at max_dets[2]. Written as CSV and
// (when built with OpenCV) drawn as PNG.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "eval/metrics/coco_evaluator.h"
#include "eval/metrics/coco_io.h"

namespace ffd::eval {

struct PrCurveSet {
  std::string file_stem;                       // "pr_all", "pr_category_3"
  std::string title;                           // "all categories (mean)", "category 3 apple"
  std::vector<std::vector<double>> precision;  // [T][R]; -1 where absent
};

// One set per category, then the mean over categories (entries > -1 averaged, -1 if none).
std::vector<PrCurveSet> PrCurves(const EvalResult& result,
                                 const std::vector<CocoCategory>& categories = {});

// "recall,iou0.50,iou0.55,...\n" then one row per recall threshold.
std::string PrCurveCsv(const EvalResult& result, const PrCurveSet& curves);

// True when PNG drawing is compiled in (OpenCV found).
bool CanDrawPrCurves();
// PNG bytes of the curves (720 x 480); throws std::runtime_error when !CanDrawPrCurves().
std::string PrCurvePng(const EvalResult& result, const PrCurveSet& curves);

// The files WritePrCurves writes, rendered in memory: (path in `dir`, bytes).
std::vector<std::pair<std::string, std::string>> RenderPrCurves(
    const EvalResult& result, const std::vector<CocoCategory>& categories, const std::string& dir);

// Writes STEM.csv (and STEM.png when it can draw) for every curve set into `dir` (created): every
// file is rendered in memory first, then each written to a temporary and renamed. Returns the
// paths.
std::vector<std::string> WritePrCurves(const EvalResult& result,
                                       const std::vector<CocoCategory>& categories,
                                       const std::string& dir);

}  // namespace ffd::eval
