// The one place where scenarios, sweeps and the regression gate get their episodes from: the
// episode runner (eval/runner/episode.h) wrapped as an EpisodeFn.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "eval/experiment/episode_record.h"
#include "eval/experiment/scenario.h"

namespace ffd::eval {

// An EpisodeFn backed by RunEpisode: maps ResolvedScenario to EpisodeConfig (scene spec, seed,
// vehicle start, detector, sensor effects, odometry model, wind, controller, task, in-loop ground
// truth) and EpisodeResult to EpisodeRecord (attempts, the evaluated frames for in-loop AP,
// latency and stage times). With `recordings_dir` set, a scenario's `record.video` and
// `record.sample_frames` go to `recordings_dir`/episode_<seed>/ (episode.mp4,
// snapshots/, sample_*.png, attempts.jsonl, episode.json); empty: nothing is recorded (sweeps
// and the gate).
// `pipelined`: the detector on a thread of its own (EpisodeConfig::pipelined_detection; the same
// results), for when a core is free for it.
// `progress`, when set, hears each running episode about once per simulated second: its seed and
// simulated time so far (called from the episode's worker thread; it never changes results).
using EpisodeTimeFn = std::function<void(uint64_t episode_seed, double sim_time_s)>;
EpisodeFn MakeEpisodeFn(const std::string& recordings_dir = "", EpisodeTimeFn progress = nullptr,
                        bool pipelined = false);

}  // namespace ffd::eval
