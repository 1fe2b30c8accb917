#include "scenes/scene_spec.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <vector>

#include "common/config_fields.h"
#include "scenes/registry.h"

namespace ffd::scenes {
namespace {

std::vector<std::string> SceneTypeNames() {
  std::vector<std::string> names;
  for (const auto& t : SceneTypes()) names.push_back(t.name);
  return names;
}

void Visit(FruitSpec& s, FieldVisitor& v) {
  v.Number("red_weight", s.red_weight, 0, 1000, "", "relative weight of red apples");
  v.Number("yellow_weight", s.yellow_weight, 0, 1000, "", "relative weight of yellow apples");
  v.Number("green_weight", s.green_weight, 0, 1000, "", "relative weight of green apples");
  v.Number("radius_mean", s.radius_mean, 0.005, 0.1, "m", "mean fruit radius");
  v.Number("radius_std", s.radius_std, 0, 0.05, "m", "standard deviation of the radius");
  v.Number("radius_min", s.radius_min, 0.005, 0.1, "m", "smallest radius (truncation)");
  v.Number("radius_max", s.radius_max, 0.005, 0.1, "m", "largest radius (truncation)");
  v.Number("density", s.density, 100, 2000, "kg/m^3", "fruit density; mass = density * volume");
  v.Number("stem_break_force", s.stem_break_force, 0.01, 1000, "N", "force that breaks a stem");
  v.Number("stem_break_torque", s.stem_break_torque, 0, 100, "N m",
           "torque that breaks a stem, 0 = unchecked");
  v.Number("stem_length", s.stem_length, 0, 0.2, "m", "visual stem length");
  IntField(v, "max_pickable", s.max_pickable, -1, 100000,
           "hanging fruit nearest the spawn that hang on breakable stems (-1 all); others static");
}

void Visit(LightingSpec& s, FieldVisitor& v) {
  v.Number("sun_elevation_deg", s.sun_elevation_deg, 5, 90, "deg",
           "sun elevation above the horizon");
  v.Number("sun_azimuth_deg", s.sun_azimuth_deg, -360, 360, "deg",
           "sun azimuth, counter-clockwise from +x");
  v.Vec3("sun_color", s.sun_color, 0, 1, "", "sun colour, linear RGB in [0, 1]");
  v.Number("sun_intensity", s.sun_intensity, 0, 2, "",
           "diffuse intensity of the sun / main lights");
  v.Number("ambient", s.ambient, 0, 1, "", "ambient light");
  v.Boolean("shadows", s.shadows, "lights cast shadows (about 2-3x render cost)");
  v.Number("sky_light", s.sky_light, 0, 2, "", "intensity of the skylight from the zenith");
  v.Vec3("sky_color", s.sky_color, 0, 1, "", "zenith colour of the orchard's sky, RGB in [0, 1]");
  v.Number("cloud_cover", s.cloud_cover, 0, 1, "", "fraction of the orchard's sky under clouds");
}

void Visit(DistractorSpec& s, FieldVisitor& v) {
  IntField(v, "fallen_fruit_per_plant", s.fallen_fruit_per_plant, 0, 50,
           "fruit on the ground per tree / section");
  IntField(v, "flowers_per_plant", s.flowers_per_plant, 0, 200,
           "red-pink flowers per tree / section");
  IntField(v, "spots_per_plant", s.spots_per_plant, 0, 200,
           "fruit-coloured spots per tree / section");
}

void Visit(OrchardSpec& s, FieldVisitor& v) {
  IntField(v, "rows", s.rows, 1, 10, "tree rows along x");
  IntField(v, "trees_per_row", s.trees_per_row, 1, 30, "trees per row");
  v.Number("row_spacing", s.row_spacing, 2, 12, "m", "distance between rows");
  v.Number("tree_spacing", s.tree_spacing, 0.8, 10, "m", "distance between trees in a row");
  v.Number("position_jitter", s.position_jitter, 0, 1, "m", "random offset of each tree");
  v.Number("trunk_height", s.trunk_height, 0.2, 3, "m", "trunk height to the canopy base");
  v.Number("trunk_radius", s.trunk_radius, 0.02, 0.3, "m", "trunk radius");
  v.Number("canopy_radius", s.canopy_radius, 0.2, 2.5, "m", "horizontal semi-axis of the canopy");
  v.Number("canopy_height", s.canopy_height, 0.3, 4, "m", "height of the canopy");
  IntField(v, "branches", s.branches, 0, 16, "main branches per tree");
  IntField(v, "fruit_per_tree", s.fruit_per_tree, 0, 200, "hanging fruit per tree (mean)");
  v.Number("leaf_density", s.leaf_density, 0, 4, "", "leaves per tree = 1500 x this");
  v.Number("ground_size", s.ground_size, 5, 200, "m", "half extent of the grass plane");
  IntField(v, "background_trees", s.background_trees, 0, 100, "far trees on the horizon");
  IntField(v, "background_rows", s.background_rows, 0, 6,
           "fruitless tree rows beyond the scene's rows on each side (its rows also go on)");
}

void Visit(FarmSpec& s, FieldVisitor& v) {
  v.Number("room_length", s.room_length, 3, 50, "m", "room extent along x");
  v.Number("room_width", s.room_width, 3, 50, "m", "room extent along y");
  v.Number("room_height", s.room_height, 2, 10, "m", "room height");
  IntField(v, "racks", s.racks, 1, 8, "rack rows along x");
  v.Number("rack_length", s.rack_length, 1, 40, "m", "rack length");
  v.Number("rack_depth", s.rack_depth, 0.3, 2, "m", "rack depth");
  v.Number("aisle_width", s.aisle_width, 1.2, 6, "m", "free width between rack faces");
  IntField(v, "tiers", s.tiers, 1, 8, "shelves per rack");
  v.Number("tier_height", s.tier_height, 0.4, 2, "m", "height between shelves");
  v.Number("first_tier_height", s.first_tier_height, 0.1, 2, "m", "lowest shelf height");
  v.Number("section_length", s.section_length, 0.3, 4, "m", "length of one trellis section");
  IntField(v, "fruit_per_section", s.fruit_per_section, 0, 100,
           "fruit per section and tier (mean)");
  v.Number("leaf_density", s.leaf_density, 0, 4, "", "leaves per metre of canopy = 330 x this");
  v.Number("white_light", s.white_light, 0, 2, "", "intensity of the white LED bars");
  v.Number("pink_light", s.pink_light, 0, 2, "", "intensity of the pink/purple LED bars");
  IntField(v, "clutter", s.clutter, 0, 50, "trays and boxes on the floor");
}

void Visit(SceneSpec& s, FieldVisitor& v) {
  // `type` is also read before the visit, since it selects the defaults (see LoadInto).
  v.Text("type", s.type, SceneTypeNames(), "scene type; absent keys take that type's defaults");
  IntField(v, "version", s.version, 1, 1, "spec format version");
  v.Section("fruit", "the fruit", [&](FieldVisitor& c) { Visit(s.fruit, c); });
  v.Section("lighting", "sun, sky and lamps", [&](FieldVisitor& c) { Visit(s.lighting, c); });
  v.Section("distractors", "fruit-like things that are not fruit",
            [&](FieldVisitor& c) { Visit(s.distractors, c); });
  v.Section("orchard", "the orchard's layout", [&](FieldVisitor& c) { Visit(s.orchard, c); });
  v.Section("farm", "the vertical farm's layout", [&](FieldVisitor& c) { Visit(s.farm, c); });
}

void CheckCrossFields(const SceneSpec& s, const std::string& name) {
  const FruitSpec& f = s.fruit;
  if (f.red_weight + f.yellow_weight + f.green_weight <= 0) {
    throw SpecError(name + ": fruit.red_weight + yellow_weight + green_weight must be > 0");
  }
  if (f.radius_min > f.radius_max || f.radius_mean < f.radius_min || f.radius_mean > f.radius_max) {
    throw SpecError(name +
                    ": fruit radii must satisfy radius_min <= radius_mean <= radius_max, got " +
                    FormatNumber(f.radius_min) + " <= " + FormatNumber(f.radius_mean) +
                    " <= " + FormatNumber(f.radius_max));
  }
  const FarmSpec& farm = s.farm;
  if (s.type == "farm") {
    const double top = farm.first_tier_height + (farm.tiers - 1) * farm.tier_height + 0.3;
    if (top > farm.room_height) {
      throw SpecError(name +
                      ": farm racks (first_tier_height + (tiers - 1) * tier_height + 0.3 m = " +
                      FormatNumber(top) +
                      " m) must fit under room_height = " + FormatNumber(farm.room_height) + " m");
    }
    const double width = farm.racks * farm.rack_depth + (farm.racks - 1) * farm.aisle_width + 1.0;
    if (width > farm.room_width) {
      throw SpecError(name +
                      ": farm racks (racks * rack_depth + (racks - 1) * aisle_width + 1 m = " +
                      FormatNumber(width) +
                      " m) must fit in room_width = " + FormatNumber(farm.room_width) + " m");
    }
    if (farm.rack_length + 1.0 > farm.room_length) {
      throw SpecError(name + ": farm rack_length + 1 m must fit in room_length = " +
                      FormatNumber(farm.room_length) + " m");
    }
  }
}

// The base's ConfigError (file, line, key, range) as the scene module's SpecError.
template <class F>
void AsSpecError(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    throw SpecError(e.what());
  }
}

void LoadInto(const YAML::Node& root, const std::string& file, SceneSpec* spec) {
  if (!root.IsMap()) throw SpecError(file + ": a scene spec must be a YAML mapping");
  if (const YAML::Node type = root["type"]) {
    if (!type.IsScalar()) throw SpecError(Where(file, type) + ": type: expected a scene type name");
    try {
      FindSceneType(type.Scalar());
    } catch (const SpecError& e) {
      throw SpecError(Where(file, type) + ": type: " + e.what());
    }
    if (type.Scalar() != spec->type) *spec = DefaultSpec(type.Scalar());
  }
  AsSpecError([&] { LoadFields(root, file, "", [&](FieldVisitor& v) { Visit(*spec, v); }); });
  CheckCrossFields(*spec, file);
}

}  // namespace

SceneSpec SceneSpecFromYaml(const std::string& yaml, const std::string& name) {
  YAML::Node root;
  AsSpecError([&] { root = ParseYaml(yaml, name); });
  SceneSpec spec = DefaultSpec("orchard");
  LoadInto(root, name, &spec);
  return spec;
}

SceneSpec LoadSceneSpec(const std::string& path) {
  YAML::Node root;
  AsSpecError([&] { root = ParseYamlFile(path); });
  SceneSpec spec = DefaultSpec("orchard");
  LoadInto(root, path, &spec);
  return spec;
}

void ApplyOverride(SceneSpec* spec, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw SpecError("override '" + assignment +
                    "': expected key.sub=value, e.g. fruit.radius_mean=0.03");
  }
  const std::string where = "override '" + assignment + "'";
  YAML::Node root(YAML::NodeType::Map);
  AsSpecError([&] {
    SetYamlPath(root, assignment.substr(0, eq), ParseYaml(assignment.substr(eq + 1), where));
  });
  LoadInto(root, where, spec);
}

void ValidateSceneSpec(const SceneSpec& spec, const std::string& name) {
  FindSceneType(spec.type);
  SceneSpec copy = spec;
  AsSpecError([&] { CheckFields(name, [&](FieldVisitor& v) { Visit(copy, v); }); });
  CheckCrossFields(spec, name);
}

std::string SceneSpecToYaml(const SceneSpec& spec) {
  SceneSpec copy = spec;
  return FieldsToYaml([&](FieldVisitor& v) { Visit(copy, v); });
}

std::string SceneSpecToJson(const SceneSpec& spec) {
  SceneSpec copy = spec;
  return FieldsToJson([&](FieldVisitor& v) { Visit(copy, v); }).dump();
}

std::string SceneSpecMarkdownTable() {
  SceneSpec spec = DefaultSpec("orchard");
  return "| key | default | range | unit | meaning |\n|---|---|---|---|---|\n" +
         FieldsMarkdownRows([&](FieldVisitor& v) { Visit(spec, v); });
}

}  // namespace ffd::scenes
