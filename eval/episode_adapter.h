// The one place where scenarios, sweeps and the regression gate get their episodes from: the
// episode runner (eval/episode.h) wrapped as an EpisodeFn.
#pragma once

#include <cstdint>
#include <string>

#include "eval/episode_record.h"
#include "eval/scenario.h"

namespace ffd::eval {

// An EpisodeFn backed by RunEpisode: maps ResolvedScenario to EpisodeConfig (scene spec, seed,
// vehicle start, detector, sensor effects, odometry model, wind, controller, task, in-loop ground
// truth) and EpisodeResult to EpisodeRecord (attempts, the evaluated frames for in-loop AP,
// latency and stage times). With `recordings_dir` set, a scenario's `record.video` and
// `record.sample_frames` go to EpisodeRecordingDir(recordings_dir, seed) (episode.mp4,
// snapshots/, sample_*.png, attempts.jsonl, episode.json); empty: nothing is recorded (sweeps
// and the gate).
EpisodeFn MakeEpisodeFn(const std::string& recordings_dir = "");

// `recordings_dir`/episode_<seed>.
std::string EpisodeRecordingDir(const std::string& recordings_dir, uint64_t episode_seed);

}  // namespace ffd::eval
