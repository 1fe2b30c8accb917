// One visitor over the fields of a configuration struct (scenarios, sweeps, suites), in the style
// of scenes/scene_spec.cc: every field is listed once, in the struct's Visit function, with its
// range, unit and meaning; loading from YAML (errors naming file, line, key and the valid range or
// choices), checking structs built in code, JSON output and the docs' Markdown table all come from
// that one list (STYLE.md rules 5 and 12).
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/config_error.h"

namespace ffd {

struct FieldVisitor {
  virtual ~FieldVisitor() = default;
  virtual void Number(const char* key, double& v, double lo, double hi, const char* unit,
                      const char* doc) = 0;
  // An optional number: absent (null) means "keep what the layer below says".
  virtual void OptNumber(const char* key, std::optional<double>& v, double lo, double hi,
                         const char* unit, const char* doc) = 0;
  virtual void Integer(const char* key, int64_t& v, int64_t lo, int64_t hi, const char* doc) = 0;
  virtual void Boolean(const char* key, bool& v, const char* doc) = 0;
  // A string; `choices` empty means free text (e.g. a path), else one of them.
  virtual void Text(const char* key, std::string& v, const std::vector<std::string>& choices,
                    const char* doc) = 0;
  virtual void Vec3(const char* key, std::array<double, 3>& v, double lo, double hi,
                    const char* unit, const char* doc) = 0;
  virtual void TextList(const char* key, std::vector<std::string>& v, const char* doc) = 0;
  virtual void IntegerList(const char* key, std::vector<int64_t>& v, int64_t lo, int64_t hi,
                           const char* doc) = 0;
  virtual void Section(const char* key, const char* doc,
                       const std::function<void(FieldVisitor&)>& body) = 0;
};

using VisitFn = std::function<void(FieldVisitor&)>;

// Fields of structs that hold int (the visitor reads and writes int64_t).
void IntField(FieldVisitor& v, const char* key, int& x, int64_t lo, int64_t hi, const char* doc);
void IntListField(FieldVisitor& v, const char* key, std::vector<int>& x, int64_t lo, int64_t hi,
                  const char* doc);

// "file:line" of a YAML node.
std::string Where(const std::string& file, const YAML::Node& node);
// %g formatting of a number; "[lo, hi] unit".
std::string FormatNumber(double x);
std::string RangeText(double lo, double hi, const char* unit);

// Parses YAML text or a file; syntax errors and unreadable files throw ConfigError with the line.
YAML::Node ParseYaml(const std::string& text, const std::string& name);
YAML::Node ParseYamlFile(const std::string& path);

// Loads the mapping `map` into the fields `visit` lists; unknown keys, wrong types and
// out-of-range values throw ConfigError. `prefix` is the dotted path of `map` ("" at the root).
void LoadFields(const YAML::Node& map, const std::string& file, const std::string& prefix,
                const VisitFn& visit);
// Checks a struct built in code against the ranges and choices; throws ConfigError naming `name`.
void CheckFields(const std::string& name, const VisitFn& visit);
// Every field as JSON (optional numbers absent: null) and as block YAML.
nlohmann::json FieldsToJson(const VisitFn& visit);
std::string FieldsToYaml(const VisitFn& visit);
// Block YAML of a JSON object (lists in flow style).
std::string JsonToYaml(const nlohmann::json& j);
// Markdown rows "| `key` | default | range | unit | meaning |" of every field.
std::string FieldsMarkdownRows(const VisitFn& visit);

// Sets the dotted `key` ("a.b.c") of the mapping `root` to `value`, creating sections on the way;
// a sweep axis and a command-line override go through here so the loader checks them like a file.
void SetYamlPath(YAML::Node root, const std::string& key, const YAML::Node& value);

}  // namespace ffd
