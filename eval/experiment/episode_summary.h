// The metrics of a group of episodes (a run, a sweep point, a suite scenario): in-loop AP pooled
// over every frame (both size presets), success and picked rates with Wilson 95 % intervals, time
// per pick, outcome and status counts, detector latency and per-stage real-time factor.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "eval/experiment/episode_record.h"
#include "eval/metrics/coco_evaluator.h"
#include "eval/metrics/coco_params.h"
#include "eval/metrics/stats.h"

namespace ffd::eval {

struct ApValues {
  double ap = -1, ap50 = -1, ap75 = -1, ap_s = -1, ap_m = -1, ap_l = -1;  // -1: no ground truth
};

struct EpisodeAggregate {
  int64_t episodes = 0;
  std::map<std::string, int64_t> statuses;  // every status, zeros included
  std::map<std::string, int64_t> outcomes;  // every controller outcome name, zeros included
  int64_t attempts = 0, successes = 0, picked = 0, target_fruit = 0;
  double success_rate = 0, picked_rate = 0;  // successes / attempts, picked / target fruit
  Interval success_ci, picked_ci;
  double time_per_pick = -1;  // s, mean duration of successful attempts; -1 none
  // Fruit passed over as unreachable, and their share of the fruit selected (attempts + them).
  int64_t skipped_unreachable = 0;
  double skipped_share = 0;
  // Of them, those at a fruit that could have been picked (the rest were at a static fruit or at
  // none: a false detection's track), and their share of the same selections.
  int64_t skipped_pickable = 0;
  double skipped_pickable_share = 0;
  ApValues ap_paper, ap_coco;
  int64_t frames = 0;
  double latency_mean_ms = -1, latency_median_ms = -1, latency_p95_ms = -1;
  double sim_time = 0;                             // s, summed
  std::map<std::string, double> stage_seconds;     // wall s, summed
  std::map<std::string, double> real_time_factor;  // sim_time / stage seconds ("total": all)
};

// Pools every frame of `episodes` (image ids ImageId(index, frame)) and evaluates them; the
// number of frames pooled in *frames when given.
EvalResult PooledEvaluation(const std::vector<const EpisodeRecord*>& episodes, SizePreset preset,
                            int64_t* frames = nullptr);
// PooledEvaluation's AP summary.
ApValues PooledAp(const std::vector<const EpisodeRecord*>& episodes, SizePreset preset);

EpisodeAggregate Aggregate(const std::vector<const EpisodeRecord*>& episodes);
EpisodeAggregate Aggregate(const std::vector<EpisodeRecord>& episodes);

nlohmann::json AggregateToJson(const EpisodeAggregate& a);
// summary.json of a run: the aggregate, the scenario's name and source, seeds and versions.
nlohmann::json SummaryJson(const ResolvedScenario& scenario,
                           const std::vector<EpisodeRecord>& episodes);
// The short table `ffdtb run` prints at the end.
std::string FormatSummaryTable(const EpisodeAggregate& a);

}  // namespace ffd::eval
