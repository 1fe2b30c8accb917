// The one place where scenarios, sweeps and the regression gate get their episodes from: the
// episode runner (eval/episode.h) wrapped as an EpisodeFn.
#pragma once

#include "eval/episode_record.h"
#include "eval/scenario.h"

namespace ffd::eval {

// An EpisodeFn backed by RunEpisode: maps ResolvedScenario to EpisodeConfig (scene spec, seed,
// vehicle start, detector, sensor effects, odometry model, wind, controller, task, in-loop ground
// truth) and EpisodeResult to EpisodeRecord (attempts, the evaluated frames for in-loop AP,
// latency and stage times).
EpisodeFn MakeEpisodeFn();

}  // namespace ffd::eval
