// What one episode gives the summaries, sweeps and the regression gate: a plain record, and the
// seam through which they get it (EpisodeFn). The episode runner fills records (through
// eval/tool/episode_adapter.cc); tests fill them with a deterministic fake. One JSON form, used for
// the JSON Lines results that a killed run resumes from.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "eval/metrics/detection_types.h"

namespace ffd::eval {

struct ResolvedScenario;

// Episode statuses: ok, or how the episode ended early (ARCHITECTURE.md: anomalies end the
// episode, never the run).
const std::vector<std::string>& EpisodeStatuses();  // ok, exception, unstable, nan

struct AttemptSummary {
  std::string outcome;  // the mission's verdict, a controller::OutcomeName ("success", ...)
  // Judged from sim truth: stem released and the fruit at rest in the bin. It may disagree with
  // the mission's verdict (a "success" whose fruit bounced out of the bin).
  bool success = false;
  bool picked = false;    // fruit detached from its stem (may have been dropped later)
  double start_time = 0;  // s, simulated
  double duration = 0;    // s, select to end
};

struct EpisodeRecord {
  std::string status = "ok";  // one of EpisodeStatuses()
  std::string message;        // why it ended early
  uint64_t seed = 0;
  uint64_t scene_seed = 0;
  int64_t target_fruit = 0;                   // fruit asked for
  double sim_time = 0;                        // s simulated
  int64_t image_width = 0, image_height = 0;  // pixels of the onboard camera
  std::vector<AttemptSummary> attempts;
  // Fruit the mission selected but passed over, as out of the arm's reach, before any attempt
  // (issue 17 reports them beside the success rate).
  int64_t skipped_unreachable = 0;
  int64_t skipped_pickable = 0;  // of them, at a fruit that could be picked (truth)
  std::vector<FrameRecord> frames;
  std::vector<double> detector_latency_ms;      // per detector call
  std::map<std::string, double> stage_seconds;  // wall s per loop stage (step, render, ...)
};

// Whether the testbed failed to run an episode (it threw): such episodes are retried once on
// resume, fail the gate and make the tools exit kExitFailed. unstable and nan are simulation
// results, counted in summaries.
inline bool EpisodeFailed(const EpisodeRecord& record) { return record.status == "exception"; }

// Runs one episode of a scenario with a seed. May throw; see RunEpisodeSafely.
using EpisodeFn = std::function<EpisodeRecord(const ResolvedScenario&, uint64_t seed)>;

// Calls `fn`; an exception becomes a record with status "exception" and its message (the run
// goes on). Checks the record (ValidateEpisodeRecord) and stamps seed and scene seed.
EpisodeRecord RunEpisodeSafely(const EpisodeFn& fn, const ResolvedScenario& scenario,
                               uint64_t seed);

// Throws std::invalid_argument on an unknown status or outcome name, success without picked, or
// negative times.
void ValidateEpisodeRecord(const EpisodeRecord& record);

// Image id of frame `frame` of the `episode_index`-th episode of a pooled set.
inline constexpr int64_t kMaxFramesPerEpisode = 1'000'000;
inline int64_t ImageId(int64_t episode_index, int64_t frame) {
  return episode_index * kMaxFramesPerEpisode + frame;
}

nlohmann::json EpisodeRecordToJson(const EpisodeRecord& record);
// Throws std::invalid_argument naming `where` on a malformed record.
EpisodeRecord EpisodeRecordFromJson(const nlohmann::json& j, const std::string& where);

}  // namespace ffd::eval
