// The registered generators (one file each). Use Generate() from registry.h rather than these.
#pragma once

#include <cstdint>

#include "scenes/scene_info.h"
#include "scenes/scene_spec.h"

namespace ffd::scenes {

SceneSpec OrchardDefaultSpec();
SceneBundle GenerateOrchard(const SceneSpec& spec, std::uint64_t seed);
SceneSpec FarmDefaultSpec();
SceneBundle GenerateFarm(const SceneSpec& spec, std::uint64_t seed);

}  // namespace ffd::scenes
