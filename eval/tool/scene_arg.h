// The --scene argument of ffdtb commands: an MJCF file, a scene spec YAML file, or the name of a
// registered scene type (its default spec), generated with --seed.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "eval/tool/cli.h"
#include "sim/world_model.h"
#include "sim/world_state.h"
#ifdef FFDTB_HAVE_SCENES
#include "scenes/registry.h"
#endif

namespace ffd::eval {

struct LoadedScene {
  sim::WorldModel model;
#ifdef FFDTB_HAVE_SCENES
  std::optional<scenes::SceneInfo> info;  // set for generated scenes
#endif
};

#ifdef FFDTB_HAVE_SCENES
// Loads or generates the scene named by `arg` (see above); throws with the valid choices.
LoadedScene LoadScene(const std::string& arg, std::uint64_t seed);
// Moves the vehicle to the scene's first spawn pose (generated scenes only) and updates kinematics.
void PlaceAtFirstSpawn(const LoadedScene& scene, sim::WorldState* state);
std::string SceneArgHelp();
#else
inline LoadedScene LoadScene(const std::string& arg, std::uint64_t) {
  return {sim::WorldModel::FromFile(ResolveAssetPath(arg))};
}
inline void PlaceAtFirstSpawn(const LoadedScene&, sim::WorldState*) {}
inline std::string SceneArgHelp() { return "MJCF scene file"; }
#endif

}  // namespace ffd::eval
