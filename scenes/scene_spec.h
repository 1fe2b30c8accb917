// The typed scene specification: plain structs with their defaults in the struct, one YAML mapping
// per struct (STYLE.md rule 5). Every field is listed once, in its struct's Visit function, with
// its valid range and unit; the YAML loader, the validator, JSON output and docs/scenes.md's table
// all come from that list.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace ffd::scenes {

// Bad user input in a spec: the message names the file, line, key and valid range or choices.
class SpecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct FruitSpec {
  // Colour variants of apples, relative weights (>= 0, not all 0).
  double red_weight = 0.6;
  double yellow_weight = 0.2;
  double green_weight = 0.2;
  double radius_mean = 0.037;    // m
  double radius_std = 0.004;     // m
  double radius_min = 0.028;     // m, truncation of the radius distribution
  double radius_max = 0.048;     // m
  double density = 800;          // kg/m^3; mass = density * 4/3 pi r^3
  double stem_break_force = 8;   // N, linear force that breaks a stem (sim breakable weld)
  double stem_break_torque = 0;  // N m, 0 = torque not checked
  double stem_length = 0.03;     // m, visual stem from fruit top to the twig
  // Hanging fruit nearest the first spawn pose that are free bodies on breakable stems; the rest
  // are static geoms (labelled, not pickable). Each costs about 7 us per physics step here
  // (MuJoCo 2.2.2 builds equality Jacobians nv wide), so this bounds the step time. -1 = all.
  int max_pickable = 60;
};

struct LightingSpec {
  double sun_elevation_deg = 55;  // deg above the horizon
  double sun_azimuth_deg = 135;   // deg, direction the sun stands in, counter-clockwise from +x
  std::array<double, 3> sun_color = {1.0, 0.96, 0.88};  // linear RGB, 0..1
  double sun_intensity = 0.75;  // diffuse scale of the sun (or the farm's main lights)
  double ambient = 0.3;         // headlight ambient, 0..1
  bool shadows = false;         // lights cast shadows (priced: about 2-3x render time on llvmpipe)
  // Skylight: a second, shadowless light from the zenith, bluish (the sky dome's light on tops).
  double sky_light = 0.25;
  std::array<double, 3> sky_color = {0.36, 0.58, 0.9};  // zenith colour of the sky (orchard)
  double cloud_cover = 0.3;  // 0..1, fraction of the orchard's sky under clouds; 1 = overcast
};

struct DistractorSpec {
  int fallen_fruit_per_plant = 1;  // fruit lying on the ground per tree / per rack section
  int flowers_per_plant = 6;       // red-pink flowers in the canopy per tree / rack section
  int spots_per_plant = 4;         // fruit-coloured spots (red leaves, labels) per tree / section
};

struct OrchardSpec {
  int rows = 2;  // tree rows, along x; the vehicle starts in an aisle at the origin
  int trees_per_row = 4;
  double row_spacing = 3.6;       // m, between row centre lines
  double tree_spacing = 2.2;      // m, between trees in a row
  double position_jitter = 0.15;  // m, random offset of each tree
  double trunk_height = 0.9;      // m, to the canopy base
  double trunk_radius = 0.07;     // m
  double canopy_radius = 0.75;    // m, horizontal semi-axis of the canopy ellipsoid
  double canopy_height = 1.4;     // m, full height of the canopy ellipsoid
  int branches = 6;               // main branches per tree (capsules)
  int fruit_per_tree = 14;        // hanging fruit per tree (mean; +-25 % per tree)
  double leaf_density = 1.0;      // leaves per tree = 1500 * leaf_density (occlusion)
  double ground_size = 30;        // m, half extent of the grass plane
  int background_trees = 12;      // cheap far trees (ellipsoids) on the horizon
  int background_rows = 2;        // fruitless rows of trees beyond the scene's rows, each side
};

struct FarmSpec {
  double room_length = 12;    // m, along x
  double room_width = 7;      // m, along y
  double room_height = 3.4;   // m
  int racks = 2;              // rack rows along x; the vehicle starts in the aisle at the origin
  double rack_length = 6;     // m
  double rack_depth = 0.8;    // m
  double aisle_width = 2.4;   // m, between the faces of neighbouring racks
  int tiers = 3;              // shelves per rack
  double tier_height = 0.95;  // m, between shelves
  double first_tier_height = 0.35;  // m, lowest shelf above the floor
  double section_length = 1.0;      // m, one trellis section ("plant") along the rack
  int fruit_per_section = 7;        // hanging fruit per section and tier (mean; +-30 %)
  double leaf_density = 1.0;        // leaves per metre of canopy = 330 * leaf_density
  double white_light = 0.55;        // diffuse intensity of the white LED bars
  double pink_light = 0.45;         // diffuse intensity of the pink/purple (red + blue) LED bars
  int clutter = 6;                  // trays and boxes on the floor
};

struct SceneSpec {
  int version = 1;
  std::string type = "orchard";  // a registered scene type (see SceneTypes())
  FruitSpec fruit;
  LightingSpec lighting;
  DistractorSpec distractors;
  OrchardSpec orchard;  // used when type == "orchard"
  FarmSpec farm;        // used when type == "farm"
};

// Loads a spec from a YAML file: a mapping with the keys of SceneSpec; absent keys keep the
// defaults of the scene type named by `type` (DefaultSpec), unknown keys and out-of-range values
// throw SpecError naming file, line, key and the valid range.
SceneSpec LoadSceneSpec(const std::string& path);
// Same from YAML text; `name` stands for the file in messages.
SceneSpec SceneSpecFromYaml(const std::string& yaml, const std::string& name = "<yaml>");
// Applies `key.sub=value` overrides (YAML scalars or flow sequences) to `spec`, checked like a
// file.
void ApplyOverride(SceneSpec* spec, const std::string& assignment);
// Checks ranges and cross-field constraints of a spec built in code; throws SpecError.
void ValidateSceneSpec(const SceneSpec& spec, const std::string& name = "<spec>");
// The spec as YAML (every field, block style) and as a JSON string, for dataset metadata.
std::string SceneSpecToYaml(const SceneSpec& spec);
std::string SceneSpecToJson(const SceneSpec& spec);
// Markdown table rows "| key | default | range | unit | comment |" of every field (docs/scenes.md).
std::string SceneSpecMarkdownTable();

}  // namespace ffd::scenes
