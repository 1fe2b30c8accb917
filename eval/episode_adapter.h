// The one place where scenarios, sweeps and the regression gate get their episodes from: the
// episode runner (eval/episode.h) wrapped as an EpisodeFn.
#pragma once

#include "eval/episode_record.h"
#include "eval/scenario.h"

namespace ffd::eval {

// An EpisodeFn backed by RunEpisode: maps ResolvedScenario to EpisodeConfig (scene spec, seed,
// spawn, detector, odometry model, controller, task) and EpisodeResult to EpisodeRecord. Fields
// the episode loop does not apply yet (sensor effects, wind, vehicle start offsets, pull timeout)
// are refused with std::invalid_argument when set, never silently ignored. Frames (in-loop AP)
// are not carried over yet: the runner logs them to frames.jsonl only.
EpisodeFn MakeEpisodeFn();

// Throws std::invalid_argument naming the first field MakeEpisodeFn would refuse, so `ffdtb run`
// fails at once instead of recording every episode as an exception.
void CheckEpisodeSupport(const ResolvedScenario& scenario);

}  // namespace ffd::eval
