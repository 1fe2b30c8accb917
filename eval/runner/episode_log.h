// An episode's files (ARCHITECTURE.md: JSON Lines appended and flushed as produced, summaries
// written to a temporary file and renamed): frames.jsonl (detections and ground truth per camera
// frame), attempts.jsonl (one judged attempt per line) and episode.json (the summary). Nothing is
// written outside the output folder; an empty folder name disables the log.
#pragma once

#include <nlohmann/json.hpp>

#include <fstream>
#include <string>
#include <vector>

#include "common/box.h"
#include "controller/detection.h"
#include "eval/runner/episode.h"
#include "scenes/label.h"

namespace ffd::eval {

// Rounded to 1 / scale, so that the JSON number prints short.
nlohmann::json Rounded(double x, double scale = 1000);
nlohmann::json Rounded(const Eigen::Vector3d& p, double scale = 1000);
// {"name": count} of the outcomes counted at least once.
nlohmann::json OutcomeCountsToJson(const OutcomeCounts& counts);
nlohmann::json AttemptToJson(const AttemptRecord& attempt);
// The summary: config essentials, counts, stage times and real-time factors, health.
nlohmann::json EpisodeResultToJson(const EpisodeResult& result, const EpisodeConfig& config);

class EpisodeLog {
 public:
  // Creates `out_dir` and truncates the files of an earlier run of the same episode.
  EpisodeLog(const std::string& out_dir, bool log_frames);

  bool enabled() const { return !out_dir_.empty(); }
  // One line per frame the detector took, written when its boxes reached the controller:
  // `time` the capture, `delivered` the arrival; `truth` may be null (not labelled); boxes
  // x0 y0 x1 y1 in px; `phase`: the mission's at capture; `boxes`: what the controller made of
  // each detection (null: not recorded).
  void Frame(int index, double time, double delivered,
             const std::vector<ffd::Detection>& detections, const scenes::GroundTruth* truth,
             double latency_ms, const std::string& phase,
             const std::vector<controller::BoxDiagnostic>* boxes);
  void Attempt(const AttemptRecord& attempt);
  void Summary(const EpisodeResult& result, const EpisodeConfig& config);

 private:
  std::string out_dir_;
  std::ofstream frames_, attempts_;
};

}  // namespace ffd::eval
