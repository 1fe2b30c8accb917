// Dataset logic shared by `ffdtb render-dataset` (which owns the image files, in eval/): presets
// like the paper's two datasets, the scene seeds of each split, and where each view is taken from.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scenes/scene_spec.h"
#include "scenes/seeds.h"
#include "scenes/viewpoints.h"

namespace ffd::scenes {

struct DatasetPreset {
  std::string name;
  std::string description;
  std::string scene_type;
  std::vector<std::string> overrides;  // spec overrides key.sub=value on the type's default
  ViewpointOptions viewpoints;
  int views_per_scene = 8;
  int width = 320, height = 256;  // px, the onboard camera's resolution
};

// Registered presets, sorted by name: "harvest" (the paper's D_h: farm racks, about 13 x 13 px
// fruit, about 13 per image) and "tree" (D_t: orchard trees, about 20 x 20 px, about 6 per image).
const std::vector<DatasetPreset>& DatasetPresets();
// Throws std::invalid_argument "Unknown dataset preset 'x'; registered: harvest, tree".
const DatasetPreset& FindDatasetPreset(const std::string& name);

// The spec a preset renders: the type's default, the preset's overrides, then `extra` overrides;
// every hanging fruit static (datasets need no physics, and compile faster).
SceneSpec PresetSpec(const DatasetPreset& preset, const std::vector<std::string>& extra = {});

// Domain randomisation of one scene: `spec` with its lighting (sun height, direction, colour and
// strength, ambient, skylight; one scene in four overcast), sky (colour, clouds), fruit (colour
// mix, size), foliage density, distractors, background trees and the farm's LED mix drawn from
// wide ranges, from `seed` alone (deterministic). Textures vary with the scene seed already.
SceneSpec RandomizeSpec(const SceneSpec& spec, std::uint64_t seed);

// Scene seed of the k-th scene of a split: DatasetSeeds(split).begin + k (throws past its end).
std::uint64_t DatasetSceneSeed(const std::string& split, std::uint64_t scene_index);
// Viewpoint `view` of the scene with `scene_seed`: SampleViewpoint with
// Rng(DeriveSeed(scene_seed, "viewpoint", view)).
Viewpoint DatasetViewpoint(const SceneInfo& info, const DatasetPreset& preset,
                           std::uint64_t scene_seed, int view);

// The zoom of a view of render-dataset --zoom (issue 14, "scales"): the factor its focal length is
// multiplied by. 1 for half the views; log-uniform in [1, kMaxDatasetZoom] for the others, so that
// fruit also appear at the 20-40 px of the real close-up photos (real_apples/val: median 29 px;
// tree renders 19 px, farm renders 12 px). Seeded by scene seed and view.
constexpr double kMaxDatasetZoom = 2.2;
double DatasetZoom(std::uint64_t scene_seed, int view);
// The vertical field of view (deg) of a camera of `fovy_deg` zoomed by `zoom`.
double ZoomedFovy(double fovy_deg, double zoom);

}  // namespace ffd::scenes
