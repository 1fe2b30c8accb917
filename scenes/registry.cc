#include "scenes/registry.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "common/assets.h"
#include "scenes/generators.h"

namespace ffd::scenes {

const std::vector<SceneType>& SceneTypes() {
  static const std::vector<SceneType> types = [] {
    std::vector<SceneType> t = {
        {"farm",
         "indoor vertical farm: multi-tier racks, LED grow lights, trellised canopy (the paper's "
         "D_h)",
         FarmDefaultSpec, GenerateFarm},
        {"orchard", "rows of apple trees on grass under the sky (the paper's D_t, outdoors)",
         OrchardDefaultSpec, GenerateOrchard},
    };
    std::sort(t.begin(), t.end(),
              [](const SceneType& a, const SceneType& b) { return a.name < b.name; });
    return t;
  }();
  return types;
}

const SceneType& FindSceneType(const std::string& name) {
  for (const auto& t : SceneTypes()) {
    if (t.name == name) return t;
  }
  std::string names;
  for (const auto& t : SceneTypes()) names += (names.empty() ? "" : ", ") + t.name;
  throw SpecError("Unknown scene type '" + name + "'; registered: " + names);
}

SceneSpec DefaultSpec(const std::string& type) { return FindSceneType(type).default_spec(); }

SceneBundle Generate(const SceneSpec& spec, std::uint64_t seed) {
  ValidateSceneSpec(spec, spec.type + " spec");
  SceneBundle bundle = FindSceneType(spec.type).generate(spec, seed);
  bundle.assets["aerial_manipulator.xml"] = VehicleMjcf();
  return bundle;
}

sim::WorldModel Compile(const SceneBundle& bundle, const sim::LoadOptions& options) {
  return sim::WorldModel::FromXmlString(
      bundle.mjcf, bundle.info.type + " seed " + std::to_string(bundle.info.seed), bundle.assets,
      options);
}

const std::string& VehicleMjcf() {
  static const std::string text = [] {
    const std::string path = AssetsDir() + "/vehicle/aerial_manipulator.xml";
    std::ifstream in(path, std::ios::binary);
    if (!in)
      throw sim::ModelError("cannot read the vehicle MJCF " + path +
                            " (set FFDTB_ASSETS to the assets folder)");
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }();
  return text;
}

}  // namespace ffd::scenes
