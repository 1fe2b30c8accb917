// The one place where scenarios, sweeps and the regression gate get their episodes from: the
// episode runner (eval/episode.h, issue 7) wrapped as an EpisodeFn. Until the runner is merged it
// throws, so `ffdtb run`, `sweep` and `regress` fail with one clear line instead of inventing
// results.
#pragma once

#include "eval/episode_record.h"

namespace ffd::eval {

// An EpisodeFn backed by RunEpisode: maps ResolvedScenario to EpisodeConfig, applies the sensor
// effects, wind and odometry model, and converts EpisodeResult to EpisodeRecord. Throws
// std::runtime_error("episode runner not built yet") in this build.
EpisodeFn MakeEpisodeFn();

}  // namespace ffd::eval
