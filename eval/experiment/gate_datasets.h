// The gate's detector checks on fixed image sets (issue 14): a suite may list datasets, each a
// COCO folder and a detector; the gate runs the detector over it and fails when AP, AP50 or AP_S
// (paper sizes) fall below the baseline's by more than the suite's ap_margin, as it does for
// in-loop AP. The scoring itself comes in as a function (the tool wires the detector registry),
// so the gate never sees a detector.
//   datasets:
//     - name: real_apples_val          # keys the baseline
//       folder: ../../data/real_apples_val   # relative to the suite file
//       detector: ffd
//       weights: ../../models/ffd_default.safetensors   # relative to the suite file
//       config: ""                     # inline key=value detector config (optional)
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace ffd::eval {

struct GateReport;

struct GateDataset {
  std::string name, folder, detector, weights, config;
};

struct DatasetScore {
  int64_t images = 0, annotations = 0;
  double ap = -1, ap50 = -1, ap_s = -1;  // paper sizes, maxDets 100
};
using DatasetScoreFn = std::function<DatasetScore(const GateDataset&)>;
using DatasetScores = std::vector<std::pair<std::string, DatasetScore>>;

// Reads the suite's optional `datasets` list; throws ConfigError naming file, line and key.
std::vector<GateDataset> LoadGateDatasets(const YAML::Node& suite_root, const std::string& path);

DatasetScores ScoreDatasets(const std::vector<GateDataset>& datasets, const DatasetScoreFn& fn);

// Appends one row per dataset and metric to *report (and fails it on a drop beyond `margin`, a
// dataset missing from either side); the baseline's "datasets" object is read when present.
void CompareDatasets(const DatasetScores& scores, const nlohmann::json& baseline, double margin,
                     GateReport* report);
nlohmann::json DatasetScoresJson(const DatasetScores& scores);

}  // namespace ffd::eval
