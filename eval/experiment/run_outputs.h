// `ffdtb run`: the episodes of one scenario, resumable (episodes.jsonl), and the files a run
// leaves in its output folder:
//   resolved.json     the resolved scenario with versions and seeds
//   ground_truth.json COCO ground truth of every in-loop frame (images, annotations, categories)
//   detections.json   COCO results list [{image_id, category_id, bbox, score}]
//   attempts.jsonl    one line per grasp attempt
//   summary.json      EpisodeAggregate (eval/experiment/episode_summary.h) + scenario, seeds,
//   versions
// Image ids are ImageId(episode index in seed order, frame), so external COCO tools re-score the
// same pooled set summary.json reports.
#pragma once

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

#include "eval/experiment/episode_record.h"
#include "eval/experiment/scenario.h"

namespace ffd::eval {

struct RunOptions {
  std::string out_dir;
  int jobs = 1;
  int64_t max_episodes = -1;  // stop after this many new episodes (-1: all)
  std::function<void(int64_t done, int64_t total)> progress;
};

// Runs the scenario's episodes not yet in out_dir/episodes.jsonl and returns every episode's
// record in seed order (resumed ones included).
std::vector<EpisodeRecord> RunScenario(const ResolvedScenario& scenario, const EpisodeFn& fn,
                                       const RunOptions& options);

nlohmann::json CocoGroundTruthJson(const std::vector<EpisodeRecord>& episodes);
nlohmann::json CocoResultsJson(const std::vector<EpisodeRecord>& episodes);
std::string AttemptsJsonl(const std::vector<EpisodeRecord>& episodes);

// Writes the five files (each through a temporary file and a rename); returns their paths.
std::vector<std::string> WriteRunOutputs(const std::string& out_dir,
                                         const ResolvedScenario& scenario,
                                         const std::vector<EpisodeRecord>& episodes);

}  // namespace ffd::eval
