// The regression gate: a suite of short scenarios run through an EpisodeFn and compared with a
// baseline JSON. A check fails when
//   - grasp success (successful attempts / attempts) or the picked rate (fruit picked / target
//     fruit) is lower than the baseline's by more than chance explains: one-sided Fisher exact
//     test on the counts (eval/metrics/stats.h), p < alpha (default 0.05);
//     The same test runs on the counts pooled over the suite's scenarios (row "(all)").
//   - in-loop AP or AP_S (paper sizes) is lower than the baseline's by more than ap_margin
//     (default 0.05, absolute).
// Suite YAML (version 1): name, alpha, ap_margin, scenarios (paths relative to the suite file),
// datasets (optional, gate_datasets.h).
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "eval/experiment/episode_record.h"
#include "eval/experiment/gate_datasets.h"
#include "eval/experiment/scenario.h"

namespace ffd::eval {

struct Suite {
  std::string source, name;
  double alpha = 0.05;
  double ap_margin = 0.05;
  std::vector<ResolvedScenario> scenarios;  // names unique
  std::vector<GateDataset> datasets;        // detector checks on fixed image sets (gate_datasets.h)
};

// Loads a suite and every scenario it lists; throws ConfigError naming file, line and key.
Suite LoadSuite(const std::string& path);

// What a scenario's episodes gave, as the baseline stores it.
struct ScenarioTally {
  int64_t episodes = 0, attempts = 0, successes = 0, picked = 0, target_fruit = 0;
  double ap = -1, ap_s = -1;    // paper sizes; -1: no ground truth
  int64_t failed_episodes = 0;  // status other than ok
};

ScenarioTally Tally(const std::vector<EpisodeRecord>& episodes);

// Runs every scenario's episodes (jobs threads); result per scenario name, in suite order.
std::vector<std::pair<std::string, ScenarioTally>> RunSuite(const Suite& suite, const EpisodeFn& fn,
                                                            int jobs);

struct GateRow {
  std::string scenario, metric;     // metric: success, picked, AP, AP_S
  std::string baseline, candidate;  // "12/20 = 0.600", "0.712"
  double p_value = -1;              // count metrics
  double drop = 0;                  // baseline - candidate (rate or AP)
  bool failed = false;
  std::string note;  // why it failed, or "new scenario", "no baseline"
};

struct GateReport {
  std::vector<GateRow> rows;
  bool failed = false;
};

// Compares tallies with the baseline JSON (as written by BaselineJson).
GateReport CompareToBaseline(const Suite& suite,
                             const std::vector<std::pair<std::string, ScenarioTally>>& results,
                             const nlohmann::json& baseline);
// Reads a baseline file; throws std::runtime_error naming the path (missing: says how to create
// it).
nlohmann::json ReadBaseline(const std::string& path);
nlohmann::json BaselineJson(const Suite& suite,
                            const std::vector<std::pair<std::string, ScenarioTally>>& results);
// The table of every check ("FAIL" rows first is left to the reader: suite order is kept).
std::string FormatGateReport(const GateReport& report);

}  // namespace ffd::eval
