#include "eval/episode_adapter.h"

#include <stdexcept>

namespace ffd::eval {

EpisodeFn MakeEpisodeFn() {
  // Connected to RunEpisode when branch `episode` is merged (docs/scenarios.md, "Integration").
  throw std::runtime_error(
      "episode runner not built yet: `ffdtb run`, `sweep` and `regress` need eval/episode (issue "
      "7)");
}

}  // namespace ffd::eval
