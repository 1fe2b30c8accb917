#include "detector/detector_config.h"

#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/config_fields.h"

namespace ffd::detector {
namespace {

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::string Join(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

[[noreturn]] void Expected(const ConfigEntry& e, const std::string& what) {
  throw std::invalid_argument(e.where + ": " + e.key + " = '" + e.value + "': expected " + what);
}

}  // namespace

std::vector<ConfigEntry> ReadDetectorConfig(const std::string& config) {
  if (config.empty()) return {};
  std::vector<ConfigEntry> entries;
  std::set<std::string> seen;
  auto add = [&](ConfigEntry e) {
    if (!seen.insert(e.key).second)
      throw std::invalid_argument(e.where + ": key '" + e.key + "' given twice");
    entries.push_back(std::move(e));
  };
  if (IsInlineDetectorConfig(config)) {
    std::stringstream ss(config);
    for (std::string part; std::getline(ss, part, ';');) {
      const std::string pair = Trim(part);
      if (pair.empty()) continue;
      const size_t eq = pair.find('=');
      const std::string where = "config '" + config + "'";
      if (eq == std::string::npos || Trim(pair.substr(0, eq)).empty())
        throw std::invalid_argument(where + ": expected 'key=value', got '" + pair + "'");
      add({Trim(pair.substr(0, eq)), Trim(pair.substr(eq + 1)), where});
    }
    return entries;
  }
  // A file: a flat YAML mapping, read by the base's parser (lines, duplicate keys).
  YAML::Node root;
  try {
    root = ParseYamlFile(config);
  } catch (const ConfigError& e) {
    throw std::invalid_argument(std::string("detector config ") + e.what());
  }
  if (root.IsNull()) return {};
  if (!root.IsMap())
    throw std::invalid_argument(Where(config, root) + ": expected a mapping of key: value");
  for (const auto& kv : root) {
    const std::string where = Where(config, kv.first);
    std::string value;
    if (kv.second.IsScalar()) {
      value = kv.second.Scalar();
    } else if (kv.second.IsSequence()) {  // [a, b, c]: the comma list ConfigDoubles reads
      for (const auto& item : kv.second) {
        if (!item.IsScalar())
          throw std::invalid_argument(where + ": " + kv.first.Scalar() +
                                      ": expected a list of values");
        value += (value.empty() ? "" : ",") + item.Scalar();
      }
    } else if (!kv.second.IsNull()) {
      throw std::invalid_argument(where + ": " + kv.first.Scalar() + ": expected a value");
    }
    add({kv.first.Scalar(), value, where});
  }
  return entries;
}

int ConfigInt(const ConfigEntry& e, int min, int max) {
  char* end = nullptr;
  const long v = std::strtol(e.value.c_str(), &end, 10);
  if (e.value.empty() || *end != '\0' || v < min || v > max) {
    Expected(e, "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return static_cast<int>(v);
}

double ConfigDouble(const ConfigEntry& e, double min, double max) {
  char* end = nullptr;
  const double v = std::strtod(e.value.c_str(), &end);
  if (e.value.empty() || *end != '\0' || !(v >= min && v <= max)) {
    std::ostringstream os;
    os << "a number in [" << min << ", " << max << "]";
    Expected(e, os.str());
  }
  return v;
}

std::vector<double> ConfigDoubles(const ConfigEntry& e, size_t count) {
  std::vector<double> values;
  std::stringstream ss(e.value);
  std::string part;
  while (std::getline(ss, part, ',')) {
    const std::string t = Trim(part);
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (t.empty() || *end != '\0') Expected(e, std::to_string(count) + " comma-separated numbers");
    values.push_back(v);
  }
  if (values.size() != count) Expected(e, std::to_string(count) + " comma-separated numbers");
  return values;
}

std::string ConfigChoice(const ConfigEntry& e, const std::vector<std::string>& choices) {
  for (const std::string& c : choices) {
    if (e.value == c) return c;
  }
  Expected(e, "one of " + Join(choices));
}

void ThrowUnknownKey(const ConfigEntry& e, const std::string& detector,
                     const std::vector<std::string>& valid) {
  throw std::invalid_argument(e.where + ": unknown key '" + e.key + "' for detector '" + detector +
                              "'; valid keys: " + Join(valid));
}

}  // namespace ffd::detector
