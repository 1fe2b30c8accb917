#include "scenes/dataset.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "scenes/rng.h"

#include "scenes/registry.h"

namespace ffd::scenes {

const std::vector<DatasetPreset>& DatasetPresets() {
  static const std::vector<DatasetPreset> presets = [] {
    std::vector<DatasetPreset> p(2);
    p[0].name = "harvest";
    p[0].description =
        "vertical-farm racks seen from the aisle: small fruit (~13x13 px), ~13 per image (D_h)";
    p[0].scene_type = "farm";
    p[0].overrides = {"farm.fruit_per_section=9"};
    p[0].viewpoints.standoff_min =
        0.4;  // m beyond face.min_standoff: camera 0.85-1.2 m from the face
    p[0].viewpoints.standoff_max = 0.6;
    p[0].viewpoints.height_jitter = 0.2;
    p[0].viewpoints.lateral_jitter = 1.0;
    p[0].views_per_scene = 10;
    p[1].name = "tree";
    p[1].description = "one orchard tree seen from around it: fruit ~20x20 px, ~6 per image (D_t)";
    p[1].scene_type = "orchard";
    // Like the paper's D_t: one tree (with the orchard's grass, sky and far trees behind it).
    p[1].overrides = {"orchard.rows=1", "orchard.trees_per_row=1", "orchard.fruit_per_tree=40"};
    p[1].viewpoints.standoff_min = -0.25;  // camera 0.2-0.45 m beyond the crown's extent
    p[1].viewpoints.standoff_max = 0.0;
    p[1].viewpoints.height_jitter = 0.35;
    p[1].viewpoints.lateral_jitter = 0.6;
    p[1].views_per_scene = 8;
    std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
    return p;
  }();
  return presets;
}

const DatasetPreset& FindDatasetPreset(const std::string& name) {
  for (const auto& p : DatasetPresets()) {
    if (p.name == name) return p;
  }
  std::string names;
  for (const auto& p : DatasetPresets()) names += (names.empty() ? "" : ", ") + p.name;
  throw std::invalid_argument("Unknown dataset preset '" + name + "'; registered: " + names);
}

SceneSpec PresetSpec(const DatasetPreset& preset, const std::vector<std::string>& extra) {
  SceneSpec spec = DefaultSpec(preset.scene_type);
  for (const auto& o : preset.overrides) ApplyOverride(&spec, o);
  for (const auto& o : extra) ApplyOverride(&spec, o);
  spec.fruit.max_pickable = 0;
  return spec;
}

SceneSpec RandomizeSpec(const SceneSpec& spec, std::uint64_t seed) {
  Rng rng(DeriveSeed(seed, "domain_randomization"));
  SceneSpec s = spec;
  LightingSpec& l = s.lighting;
  const bool overcast = rng.Bernoulli(0.25);
  l.sun_elevation_deg = rng.Uniform(15, 85);
  l.sun_azimuth_deg = rng.Uniform(-180, 180);  // front-lit to backlit
  const double warm = rng.Uniform(0, 1);
  l.sun_color = {1.0, 1.0 - 0.1 * warm, 1.0 - 0.25 * warm};
  l.sun_intensity = overcast ? rng.Uniform(0.15, 0.4) : rng.Uniform(0.5, 1.1);
  l.ambient = overcast ? rng.Uniform(0.4, 0.6) : rng.Uniform(0.15, 0.45);
  l.sky_light = rng.Uniform(0.05, 0.5);
  l.cloud_cover = overcast ? rng.Uniform(0.85, 1.0) : rng.Uniform(0.0, 0.6);
  l.sky_color = {rng.Uniform(0.25, 0.5), rng.Uniform(0.5, 0.7), rng.Uniform(0.82, 0.98)};

  FruitSpec& f = s.fruit;
  f.red_weight = rng.Uniform(0.3, 1.0);
  f.yellow_weight = rng.Uniform(0.0, 0.4);
  f.green_weight = rng.Uniform(0.0, 0.4);
  const double scale = rng.Uniform(0.85, 1.18);
  f.radius_mean = std::clamp(f.radius_mean * scale, 0.005, 0.1);
  f.radius_min = std::clamp(f.radius_min * scale, 0.005, f.radius_mean);
  f.radius_max = std::clamp(f.radius_max * scale, f.radius_mean, 0.1);

  DistractorSpec& d = s.distractors;
  d.flowers_per_plant = static_cast<int>(std::lround(d.flowers_per_plant * rng.Uniform(0, 2)));
  d.spots_per_plant = static_cast<int>(std::lround(d.spots_per_plant * rng.Uniform(0, 2)));
  if (s.type == "orchard") {
    d.fallen_fruit_per_plant = static_cast<int>(rng.UniformInt(0, 3));
    s.orchard.leaf_density = std::clamp(s.orchard.leaf_density * rng.Uniform(0.7, 1.35), 0.0, 4.0);
    s.orchard.background_trees = static_cast<int>(rng.UniformInt(4, 30));
  } else if (s.type == "farm") {
    s.farm.leaf_density = std::clamp(s.farm.leaf_density * rng.Uniform(0.7, 1.35), 0.0, 4.0);
    s.farm.white_light = rng.Uniform(0.2, 0.9);
    s.farm.pink_light = rng.Uniform(0.0, 0.7);
  }
  ValidateSceneSpec(s, "randomized spec");
  return s;
}

std::uint64_t DatasetSceneSeed(const std::string& split, std::uint64_t scene_index) {
  const SeedRange range = DatasetSeeds(split);
  if (scene_index >= range.size()) {
    throw std::invalid_argument("scene index " + std::to_string(scene_index) + " is past the " +
                                split + " seed range (" + std::to_string(range.size()) +
                                " scenes)");
  }
  return range.begin + scene_index;
}

Viewpoint DatasetViewpoint(const SceneInfo& info, const DatasetPreset& preset,
                           std::uint64_t scene_seed, int view) {
  Rng rng(DeriveSeed(scene_seed, "viewpoint", static_cast<std::uint64_t>(view)));
  return SampleViewpoint(info, preset.viewpoints, rng);
}

double DatasetZoom(std::uint64_t scene_seed, int view) {
  Rng rng(DeriveSeed(scene_seed, "dataset_zoom", static_cast<std::uint64_t>(view)));
  if (!rng.Bernoulli(0.5)) return 1.0;
  return std::exp(rng.Uniform(0, std::log(kMaxDatasetZoom)));
}

double ZoomedFovy(double fovy_deg, double zoom) {
  const double half = 0.5 * fovy_deg * M_PI / 180;
  return 2 * std::atan(std::tan(half) / zoom) * 180 / M_PI;
}

}  // namespace ffd::scenes
