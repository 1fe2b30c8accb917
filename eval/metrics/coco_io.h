// COCO files at the boundary: ground truth (images, annotations, categories; bbox x y w h) and the
// standard results list [{image_id, category_id, bbox, score}], the evaluation of one against the
// other, and the results JSON. Every reader throws std::runtime_error (malformed JSON: path and
// byte position) or std::invalid_argument (bad content: path, entry and value) before returning
// anything; writers write a temporary file and rename it.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "eval/metrics/coco_evaluator.h"
#include "eval/metrics/coco_summary.h"
#include "eval/metrics/detection_types.h"

namespace ffd::eval {

struct CocoCategory {
  int64_t id = 0;
  std::string name;
};

struct CocoGroundTruth {
  std::string source;                       // path or label used in messages
  std::vector<int64_t> image_ids;           // ascending, unique
  std::vector<std::string> file_names;      // per image_ids entry: "file_name" ("" when absent)
  std::vector<CocoCategory> categories;     // ascending id
  std::vector<GroundTruthBox> annotations;  // file order
};

// Annotation fields read: id, image_id, category_id, bbox [x, y, w, h], area (absent: w*h),
// iscrowd (absent: 0), ignore (absent: 0), visible_fraction and distance_m (optional).
CocoGroundTruth ParseCocoGroundTruth(const std::string& text, const std::string& source);
CocoGroundTruth ReadCocoGroundTruth(const std::string& path);

// Detections whose category is not among the ground truth's categories are dropped and counted in
// *num_unknown_category (COCOeval drops them silently); an image id not in the ground truth is an
// error (COCOeval: "Results do not correspond to current coco set").
std::vector<Detection> ParseCocoDetections(const std::string& text, const std::string& source,
                                           const CocoGroundTruth& gt,
                                           int64_t* num_unknown_category = nullptr);
std::vector<Detection> ReadCocoDetections(const std::string& path, const CocoGroundTruth& gt,
                                          int64_t* num_unknown_category = nullptr);

// COCOeval(gt, dt, 'bbox').evaluate(); .accumulate() through the streaming Evaluator: one AddFrame
// per ground-truth image. params.category_ids defaults to the ground truth's categories.
EvalResult EvaluateCoco(const CocoGroundTruth& gt, const std::vector<Detection>& detections,
                        EvalParams params);

// The results JSON: summary (12 named values and their text), per-category AP, breakdowns by
// visible fraction and distance, ground-truth counts, and the parameters used.
nlohmann::json ResultToJson(const EvalResult& result, const std::vector<SummaryLine>& summary,
                            const std::vector<CocoCategory>& categories = {});

}  // namespace ffd::eval
