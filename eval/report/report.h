// `ffdtb report OUT/<run|sweep|gate>`: one self-contained report.html per output folder. Images
// are embedded as data URIs; videos and snapshots are linked relative to the folder, so the page
// opens from the file system with no network and can be copied with its folder.
//   run    (episodes.jsonl + resolved.json): summary with intervals, identity, a table of
//          episodes, a failure gallery (frames around each failed attempt, the chain of events),
//          PR curves, AP by occlusion and by distance.
//   sweep  (results-*.jsonl): sweep.csv as a table, the plots with their bands, and the
//          sensitivity of grasp success to the sweep's conditions (eval/report/sensitivity.h).
//   gate   (gate.json, written by `ffdtb regress`): the verdict, every check with its p-value and
//          the baseline beside the new run.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "eval/experiment/gate_datasets.h"
#include "eval/experiment/regress.h"
#include "eval/report/sensitivity.h"

namespace ffd::eval::report {

enum class OutputKind { kRun, kSweep, kGate };
// Which kind of folder `dir` is; throws std::runtime_error naming it and what was expected.
OutputKind DetectOutputKind(const std::string& dir);

struct ReportOptions {
  bool failure_frames = true;  // extract frames around failures from episode videos (ffmpeg)
  int max_failures = 24;       // failed attempts shown in the gallery (the first, in seed order)
};

// Writes `dir`/report.html (through a temporary file and a rename); returns its path.
std::string WriteReport(const std::string& dir, const ReportOptions& options = {});

// The page of each kind (what WriteReport writes).
std::string RunReportHtml(const std::string& dir, const ReportOptions& options);
std::string SweepReportHtml(const std::string& dir);
std::string GateReportHtml(const std::string& dir);

// A sweep's episodes as sensitivity input: each results line's conditions (numbers and bools as
// they are, text one-hot as "key=value" against the most common value; lines written before
// conditions were recorded fall back to the axis values), successes and attempts. Detector-only
// sweeps have no attempts: throws std::runtime_error saying so.
SensitivityInput SweepSensitivityInput(const std::string& dir);

// gate.json: the suite, the verdict and every check, and both sides' tallies per scenario (as
// the baseline file writes them) and scores per dataset.
nlohmann::json GateJson(const Suite& suite, const std::string& baseline_path,
                        const nlohmann::json& baseline,
                        const std::vector<std::pair<std::string, ScenarioTally>>& results,
                        const DatasetScores& datasets, const GateReport& report);

}  // namespace ffd::eval::report
