// `ffdtb run`: the episodes of one scenario, resumable (episodes.jsonl), and the files a run
// leaves in its output folder:
//   resolved.json     the resolved scenario with versions, seeds and its identity
//                     (eval/experiment/run_identity.h: the fingerprint every episodes.jsonl line
//                     carries)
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
#include "eval/experiment/run_identity.h"
#include "eval/experiment/scenario.h"

namespace ffd::eval {

struct RunOptions {
  std::string out_dir;
  int jobs = 1;
  int64_t max_episodes = -1;  // stop after this many new episodes (-1: all)
  std::function<void(int64_t done, int64_t total)> progress;
  // Hears every episode that ends with a status other than ok, with its id ("s12"), as it ends.
  std::function<void(const std::string& id, const EpisodeRecord& record)> failed;
  // Polled before each episode starts; true: start no more (those in flight finish and are
  // logged; the rest stay pending for a resume).
  std::function<bool()> stop;
};

// Runs the scenario's episodes that out_dir/episodes.jsonl cannot stand for
// (eval/experiment/run_identity.h: no record, a record of another scenario, detector, weights or
// build, or one that threw and was not yet retried) and returns every episode's record in seed
// order (reused ones included); *stats (when set) says how many were reused and why the others ran.
// Throws std::invalid_argument on a seed listed twice.
std::vector<EpisodeRecord> RunScenario(const ResolvedScenario& scenario, const EpisodeFn& fn,
                                       const RunOptions& options, ResumeStats* stats = nullptr);

// The id of an episode in episodes.jsonl and in messages: "s<seed>".
std::string EpisodeId(uint64_t seed);

nlohmann::json CocoGroundTruthJson(const std::vector<EpisodeRecord>& episodes);
nlohmann::json CocoResultsJson(const std::vector<EpisodeRecord>& episodes);
std::string AttemptsJsonl(const std::vector<EpisodeRecord>& episodes);

// Writes the five files (each through a temporary file and a rename); returns their paths.
std::vector<std::string> WriteRunOutputs(const std::string& out_dir,
                                         const ResolvedScenario& scenario,
                                         const std::vector<EpisodeRecord>& episodes);

}  // namespace ffd::eval
