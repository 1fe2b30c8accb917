// The scene-type registry: one sorted list of named generators (STYLE.md rule 4), and Generate().
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scenes/scene_info.h"
#include "scenes/scene_spec.h"
#include "sim/world_model.h"

namespace ffd::scenes {

struct SceneType {
  std::string name;
  std::string description;
  SceneSpec (*default_spec)();
  SceneBundle (*generate)(const SceneSpec& spec, std::uint64_t seed);
};

// Every registered scene type, sorted by name.
const std::vector<SceneType>& SceneTypes();
// The type named `name`; throws SpecError "Unknown scene type 'x'; registered: farm, orchard".
const SceneType& FindSceneType(const std::string& name);
// The default spec of a scene type (its `type` field set).
SceneSpec DefaultSpec(const std::string& type);

// Validates `spec` and generates its scene. Same spec and seed: byte-identical MJCF and assets.
SceneBundle Generate(const SceneSpec& spec, std::uint64_t seed);

// Compiles a bundle; `name` defaults to "<type> seed <seed>".
sim::WorldModel Compile(const SceneBundle& bundle, const sim::LoadOptions& options = {});

// The vehicle MJCF included by generated scenes (assets/vehicle/aerial_manipulator.xml, found via
// $FFDTB_ASSETS or the source tree), read once.
const std::string& VehicleMjcf();

}  // namespace ffd::scenes
