#include "scenes/scene_spec.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <vector>

#include "scenes/registry.h"

namespace ffd::scenes {
namespace {

// One visitor over every field of the spec; each implementation does one job (load, check, print).
struct FieldVisitor {
  virtual ~FieldVisitor() = default;
  virtual void Number(const char* key, double& v, double lo, double hi, const char* unit,
                      const char* doc) = 0;
  virtual void Integer(const char* key, int& v, int lo, int hi, const char* doc) = 0;
  virtual void Boolean(const char* key, bool& v, const char* doc) = 0;
  virtual void Color(const char* key, std::array<double, 3>& v, const char* doc) = 0;
  virtual void Section(const char* key, const std::function<void(FieldVisitor&)>& body) = 0;
};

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
  v.Integer("max_pickable", s.max_pickable, -1, 100000,
            "hanging fruit nearest the spawn that hang on breakable stems (-1 all); others static");
}

void Visit(LightingSpec& s, FieldVisitor& v) {
  v.Number("sun_elevation_deg", s.sun_elevation_deg, 5, 90, "deg",
           "sun elevation above the horizon");
  v.Number("sun_azimuth_deg", s.sun_azimuth_deg, -360, 360, "deg",
           "sun azimuth, counter-clockwise from +x");
  v.Color("sun_color", s.sun_color, "sun colour, linear RGB in [0, 1]");
  v.Number("sun_intensity", s.sun_intensity, 0, 2, "",
           "diffuse intensity of the sun / main lights");
  v.Number("ambient", s.ambient, 0, 1, "", "ambient light");
  v.Boolean("shadows", s.shadows, "lights cast shadows (about 2-3x render cost)");
  v.Number("sky_light", s.sky_light, 0, 2, "", "intensity of the skylight from the zenith");
  v.Color("sky_color", s.sky_color, "zenith colour of the orchard's sky, RGB in [0, 1]");
  v.Number("cloud_cover", s.cloud_cover, 0, 1, "", "fraction of the orchard's sky under clouds");
}

void Visit(DistractorSpec& s, FieldVisitor& v) {
  v.Integer("fallen_fruit_per_plant", s.fallen_fruit_per_plant, 0, 50,
            "fruit on the ground per tree / section");
  v.Integer("flowers_per_plant", s.flowers_per_plant, 0, 200,
            "red-pink flowers per tree / section");
  v.Integer("spots_per_plant", s.spots_per_plant, 0, 200,
            "fruit-coloured spots per tree / section");
}

void Visit(OrchardSpec& s, FieldVisitor& v) {
  v.Integer("rows", s.rows, 1, 10, "tree rows along x");
  v.Integer("trees_per_row", s.trees_per_row, 1, 30, "trees per row");
  v.Number("row_spacing", s.row_spacing, 2, 12, "m", "distance between rows");
  v.Number("tree_spacing", s.tree_spacing, 0.8, 10, "m", "distance between trees in a row");
  v.Number("position_jitter", s.position_jitter, 0, 1, "m", "random offset of each tree");
  v.Number("trunk_height", s.trunk_height, 0.2, 3, "m", "trunk height to the canopy base");
  v.Number("trunk_radius", s.trunk_radius, 0.02, 0.3, "m", "trunk radius");
  v.Number("canopy_radius", s.canopy_radius, 0.2, 2.5, "m", "horizontal semi-axis of the canopy");
  v.Number("canopy_height", s.canopy_height, 0.3, 4, "m", "height of the canopy");
  v.Integer("branches", s.branches, 0, 16, "main branches per tree");
  v.Integer("fruit_per_tree", s.fruit_per_tree, 0, 200, "hanging fruit per tree (mean)");
  v.Number("leaf_density", s.leaf_density, 0, 4, "", "leaves per tree = 1500 x this");
  v.Number("ground_size", s.ground_size, 5, 200, "m", "half extent of the grass plane");
  v.Integer("background_trees", s.background_trees, 0, 100, "far trees on the horizon");
  v.Integer("background_rows", s.background_rows, 0, 6,
            "fruitless tree rows beyond the scene's rows on each side (its rows also go on)");
}

void Visit(FarmSpec& s, FieldVisitor& v) {
  v.Number("room_length", s.room_length, 3, 50, "m", "room extent along x");
  v.Number("room_width", s.room_width, 3, 50, "m", "room extent along y");
  v.Number("room_height", s.room_height, 2, 10, "m", "room height");
  v.Integer("racks", s.racks, 1, 8, "rack rows along x");
  v.Number("rack_length", s.rack_length, 1, 40, "m", "rack length");
  v.Number("rack_depth", s.rack_depth, 0.3, 2, "m", "rack depth");
  v.Number("aisle_width", s.aisle_width, 1.2, 6, "m", "free width between rack faces");
  v.Integer("tiers", s.tiers, 1, 8, "shelves per rack");
  v.Number("tier_height", s.tier_height, 0.4, 2, "m", "height between shelves");
  v.Number("first_tier_height", s.first_tier_height, 0.1, 2, "m", "lowest shelf height");
  v.Number("section_length", s.section_length, 0.3, 4, "m", "length of one trellis section");
  v.Integer("fruit_per_section", s.fruit_per_section, 0, 100, "fruit per section and tier (mean)");
  v.Number("leaf_density", s.leaf_density, 0, 4, "", "leaves per metre of canopy = 330 x this");
  v.Number("white_light", s.white_light, 0, 2, "", "intensity of the white LED bars");
  v.Number("pink_light", s.pink_light, 0, 2, "", "intensity of the pink/purple LED bars");
  v.Integer("clutter", s.clutter, 0, 50, "trays and boxes on the floor");
}

void Visit(SceneSpec& s, FieldVisitor& v) {
  v.Integer("version", s.version, 1, 1, "spec format version");
  // `type` is read before the visit (it selects the defaults); see LoadInto.
  v.Section("fruit", [&](FieldVisitor& c) { Visit(s.fruit, c); });
  v.Section("lighting", [&](FieldVisitor& c) { Visit(s.lighting, c); });
  v.Section("distractors", [&](FieldVisitor& c) { Visit(s.distractors, c); });
  v.Section("orchard", [&](FieldVisitor& c) { Visit(s.orchard, c); });
  v.Section("farm", [&](FieldVisitor& c) { Visit(s.farm, c); });
}

std::string Fmt(double x) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%g", x);
  return buf;
}

std::string RangeText(double lo, double hi, const char* unit) {
  std::string text = "[" + Fmt(lo) + ", " + Fmt(hi) + "]";
  if (unit && *unit) text += std::string(" ") + unit;
  return text;
}

// Checks values against their ranges; `prefix` is the dotted path of the section.
struct Checker : FieldVisitor {
  std::string name, prefix;
  Checker(std::string n, std::string p) : name(std::move(n)), prefix(std::move(p)) {}
  void Fail(const char* key, const std::string& value, const std::string& range) const {
    throw SpecError(name + ": " + prefix + key + " = " + value +
                    " is out of range; valid: " + range);
  }
  void Number(const char* key, double& v, double lo, double hi, const char* unit,
              const char*) override {
    if (!(v >= lo && v <= hi)) Fail(key, Fmt(v), RangeText(lo, hi, unit));
  }
  void Integer(const char* key, int& v, int lo, int hi, const char*) override {
    if (v < lo || v > hi) Fail(key, std::to_string(v), RangeText(lo, hi, ""));
  }
  void Boolean(const char*, bool&, const char*) override {}
  void Color(const char* key, std::array<double, 3>& v, const char*) override {
    for (double c : v) {
      if (!(c >= 0 && c <= 1)) Fail(key, Fmt(c), "each channel in [0, 1]");
    }
  }
  void Section(const char* key, const std::function<void(FieldVisitor&)>& body) override {
    Checker child(name, prefix + key + ".");
    body(child);
  }
};

std::string Where(const std::string& file, const YAML::Node& node) {
  return file + ":" + std::to_string(node.Mark().line + 1);
}

// Reads a YAML mapping into the fields; unknown keys and bad values are errors with file and line.
struct Loader : FieldVisitor {
  std::string file, prefix;
  YAML::Node map;
  std::set<std::string> known;
  Loader(std::string f, std::string p, YAML::Node m)
      : file(std::move(f)), prefix(std::move(p)), map(std::move(m)) {}

  YAML::Node Get(const char* key) {
    known.insert(key);
    return map[key];
  }
  [[noreturn]] void Fail(const YAML::Node& node, const char* key, const std::string& what) const {
    throw SpecError(Where(file, node) + ": " + prefix + key + ": " + what);
  }
  template <class T>
  T As(const YAML::Node& node, const char* key, const char* expected) {
    if (!node.IsScalar()) Fail(node, key, std::string("expected ") + expected);
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      Fail(node, key, std::string("expected ") + expected + ", got '" + node.Scalar() + "'");
    }
  }
  void Number(const char* key, double& v, double lo, double hi, const char* unit,
              const char*) override {
    const YAML::Node node = Get(key);
    if (!node) return;
    const double x = As<double>(node, key, "a number");
    if (!(x >= lo && x <= hi))
      Fail(node, key, Fmt(x) + " is out of range; valid: " + RangeText(lo, hi, unit));
    v = x;
  }
  void Integer(const char* key, int& v, int lo, int hi, const char*) override {
    const YAML::Node node = Get(key);
    if (!node) return;
    const long long x = As<long long>(node, key, "an integer");
    if (x < lo || x > hi)
      Fail(node, key, std::to_string(x) + " is out of range; valid: " + RangeText(lo, hi, ""));
    v = static_cast<int>(x);
  }
  void Boolean(const char* key, bool& v, const char*) override {
    const YAML::Node node = Get(key);
    if (node) v = As<bool>(node, key, "true or false");
  }
  void Color(const char* key, std::array<double, 3>& v, const char*) override {
    const YAML::Node node = Get(key);
    if (!node) return;
    if (!node.IsSequence() || node.size() != 3)
      Fail(node, key, "expected [r, g, b] with each channel in [0, 1]");
    for (int i = 0; i < 3; ++i) {
      const double c = As<double>(node[i], key, "a number");
      if (!(c >= 0 && c <= 1))
        Fail(node[i], key, Fmt(c) + " is out of range; valid: each channel in [0, 1]");
      v[i] = c;
    }
  }
  void Section(const char* key, const std::function<void(FieldVisitor&)>& body) override {
    const YAML::Node node = Get(key);
    if (!node || node.IsNull()) return;
    if (!node.IsMap()) Fail(node, key, "expected a mapping");
    Loader child(file, prefix + key + ".", node);
    body(child);
    child.CheckUnknown();
  }
  void CheckUnknown() const {
    for (const auto& kv : map) {
      const std::string key = kv.first.Scalar();
      if (known.count(key)) continue;
      std::string valid;
      for (const auto& k : known) valid += (valid.empty() ? "" : ", ") + k;
      throw SpecError(Where(file, kv.first) + ": unknown key '" + prefix + key +
                      "'; valid keys: " + valid);
    }
  }
};

void CheckCrossFields(const SceneSpec& s, const std::string& name) {
  const FruitSpec& f = s.fruit;
  if (f.red_weight + f.yellow_weight + f.green_weight <= 0) {
    throw SpecError(name + ": fruit.red_weight + yellow_weight + green_weight must be > 0");
  }
  if (f.radius_min > f.radius_max || f.radius_mean < f.radius_min || f.radius_mean > f.radius_max) {
    throw SpecError(name +
                    ": fruit radii must satisfy radius_min <= radius_mean <= radius_max, got " +
                    Fmt(f.radius_min) + " <= " + Fmt(f.radius_mean) + " <= " + Fmt(f.radius_max));
  }
  const FarmSpec& farm = s.farm;
  if (s.type == "farm") {
    const double top = farm.first_tier_height + (farm.tiers - 1) * farm.tier_height + 0.3;
    if (top > farm.room_height) {
      throw SpecError(
          name + ": farm racks (first_tier_height + (tiers - 1) * tier_height + 0.3 m = " +
          Fmt(top) + " m) must fit under room_height = " + Fmt(farm.room_height) + " m");
    }
    const double width = farm.racks * farm.rack_depth + (farm.racks - 1) * farm.aisle_width + 1.0;
    if (width > farm.room_width) {
      throw SpecError(name +
                      ": farm racks (racks * rack_depth + (racks - 1) * aisle_width + 1 m = " +
                      Fmt(width) + " m) must fit in room_width = " + Fmt(farm.room_width) + " m");
    }
    if (farm.rack_length + 1.0 > farm.room_length) {
      throw SpecError(name + ": farm rack_length + 1 m must fit in room_length = " +
                      Fmt(farm.room_length) + " m");
    }
  }
}

void LoadInto(const YAML::Node& root, const std::string& file, SceneSpec* spec) {
  if (!root.IsMap()) throw SpecError(file + ": a scene spec must be a YAML mapping");
  Loader loader(file, "", root);
  const YAML::Node type = loader.Get("type");
  if (type) {
    const std::string name = loader.As<std::string>(type, "type", "a scene type name");
    try {
      FindSceneType(name);
    } catch (const SpecError& e) {
      throw SpecError(Where(file, type) + ": type: " + e.what());
    }
    if (name != spec->type) *spec = DefaultSpec(name);
  }
  Visit(*spec, loader);
  loader.CheckUnknown();
  CheckCrossFields(*spec, file);
}

// Writes every field as YAML (block style) or JSON.
struct YamlWriter : FieldVisitor {
  YAML::Emitter* out;
  explicit YamlWriter(YAML::Emitter* o) : out(o) {}
  void Number(const char* key, double& v, double, double, const char*, const char*) override {
    *out << YAML::Key << key << YAML::Value << v;
  }
  void Integer(const char* key, int& v, int, int, const char*) override {
    *out << YAML::Key << key << YAML::Value << v;
  }
  void Boolean(const char* key, bool& v, const char*) override {
    *out << YAML::Key << key << YAML::Value << v;
  }
  void Color(const char* key, std::array<double, 3>& v, const char*) override {
    *out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq << v[0] << v[1] << v[2]
         << YAML::EndSeq;
  }
  void Section(const char* key, const std::function<void(FieldVisitor&)>& body) override {
    *out << YAML::Key << key << YAML::Value << YAML::BeginMap;
    body(*this);
    *out << YAML::EndMap;
  }
};

struct JsonWriter : FieldVisitor {
  nlohmann::json* out;
  explicit JsonWriter(nlohmann::json* o) : out(o) {}
  void Number(const char* key, double& v, double, double, const char*, const char*) override {
    (*out)[key] = v;
  }
  void Integer(const char* key, int& v, int, int, const char*) override { (*out)[key] = v; }
  void Boolean(const char* key, bool& v, const char*) override { (*out)[key] = v; }
  void Color(const char* key, std::array<double, 3>& v, const char*) override { (*out)[key] = v; }
  void Section(const char* key, const std::function<void(FieldVisitor&)>& body) override {
    nlohmann::json child = nlohmann::json::object();
    JsonWriter w(&child);
    body(w);
    (*out)[key] = child;
  }
};

struct MarkdownWriter : FieldVisitor {
  std::string* out;
  std::string prefix;
  MarkdownWriter(std::string* o, std::string p) : out(o), prefix(std::move(p)) {}
  void Row(const char* key, const std::string& def, const std::string& range, const char* unit,
           const char* doc) {
    *out +=
        "| `" + prefix + key + "` | " + def + " | " + range + " | " + unit + " | " + doc + " |\n";
  }
  void Number(const char* key, double& v, double lo, double hi, const char* unit,
              const char* doc) override {
    Row(key, Fmt(v), RangeText(lo, hi, ""), unit, doc);
  }
  void Integer(const char* key, int& v, int lo, int hi, const char* doc) override {
    Row(key, std::to_string(v), RangeText(lo, hi, ""), "", doc);
  }
  void Boolean(const char* key, bool& v, const char* doc) override {
    Row(key, v ? "true" : "false", "true, false", "", doc);
  }
  void Color(const char* key, std::array<double, 3>& v, const char* doc) override {
    Row(key, "[" + Fmt(v[0]) + ", " + Fmt(v[1]) + ", " + Fmt(v[2]) + "]", "[0, 1] each", "", doc);
  }
  void Section(const char* key, const std::function<void(FieldVisitor&)>& body) override {
    MarkdownWriter child(out, prefix + key + ".");
    body(child);
  }
};

}  // namespace

SceneSpec SceneSpecFromYaml(const std::string& yaml, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw SpecError(name + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  SceneSpec spec = DefaultSpec("orchard");
  LoadInto(root, name, &spec);
  return spec;
}

SceneSpec LoadSceneSpec(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw SpecError(path + ": cannot read the scene spec file");
  } catch (const YAML::Exception& e) {
    throw SpecError(path + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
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
  const std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  // Build the nested YAML mapping "a: {b: value}" and load it over the spec.
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  std::string yaml;
  for (size_t i = 0; i < parts.size(); ++i)
    yaml += parts[i] + ": " + (i + 1 < parts.size() ? "{" : "");
  yaml += value + std::string(parts.size() - 1, '}');
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw SpecError("override '" + assignment + "': " + e.msg);
  }
  LoadInto(root, "override '" + assignment + "'", spec);
}

void ValidateSceneSpec(const SceneSpec& spec, const std::string& name) {
  FindSceneType(spec.type);
  SceneSpec copy = spec;
  Checker checker(name, "");
  Visit(copy, checker);
  CheckCrossFields(spec, name);
}

std::string SceneSpecToYaml(const SceneSpec& spec) {
  SceneSpec copy = spec;
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "type" << YAML::Value << copy.type;
  YamlWriter writer(&out);
  Visit(copy, writer);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::string SceneSpecToJson(const SceneSpec& spec) {
  SceneSpec copy = spec;
  nlohmann::json j = {{"type", copy.type}};
  JsonWriter writer(&j);
  Visit(copy, writer);
  return j.dump();
}

std::string SceneSpecMarkdownTable() {
  std::string out = "| key | default | range | unit | meaning |\n|---|---|---|---|---|\n";
  out += "| `type` | orchard | " + [] {
    std::string names;
    for (const auto& t : SceneTypes()) names += (names.empty() ? "" : ", ") + t.name;
    return names;
  }() + " | | scene type; absent keys take that type's defaults |\n";
  SceneSpec spec = DefaultSpec("orchard");
  MarkdownWriter writer(&out, "");
  Visit(spec, writer);
  return out;
}

}  // namespace ffd::scenes
