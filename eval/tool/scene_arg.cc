#include "eval/tool/scene_arg.h"

#include <filesystem>

#include "scenes/viewpoints.h"

namespace ffd::eval {

LoadedScene LoadScene(const std::string& arg, std::uint64_t seed) {
  namespace fs = std::filesystem;
  const std::string ext = fs::path(arg).extension().string();
  if (ext == ".yaml" || ext == ".yml") {
    const scenes::SceneBundle bundle =
        scenes::Generate(scenes::LoadSceneSpec(ResolveAssetPath(arg)), seed);
    return {scenes::Compile(bundle), bundle.info};
  }
  if (!fs::exists(arg) && !fs::exists(ResolveAssetPath(arg)) && ext.empty()) {
    const scenes::SceneBundle bundle =
        scenes::Generate(scenes::DefaultSpec(arg), seed);  // throws listing the types
    return {scenes::Compile(bundle), bundle.info};
  }
  return {sim::WorldModel::FromFile(ResolveAssetPath(arg)), std::nullopt};
}

void PlaceAtFirstSpawn(const LoadedScene& scene, sim::WorldState* state) {
  if (!scene.info || scene.info->spawn.empty()) return;
  const scenes::SpawnPose& pose = scene.info->spawn.front();
  scenes::SetVehiclePose(scene.model, state, pose.position, pose.yaw, 0.0);
}

std::string SceneArgHelp() {
  std::string names;
  for (const auto& t : scenes::SceneTypes()) names += (names.empty() ? "" : ", ") + t.name;
  return "MJCF file, scene spec YAML, or a scene type (" + names + ") generated with --seed";
}

}  // namespace ffd::eval
