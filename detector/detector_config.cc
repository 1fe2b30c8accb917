#include "detector/detector_config.h"

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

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
  std::vector<std::string> lines;
  std::vector<std::string> wheres;
  if (IsInlineDetectorConfig(config)) {
    std::stringstream ss(config);
    std::string part;
    while (std::getline(ss, part, ';')) {
      lines.push_back(part);
      wheres.push_back("config '" + config + "'");
    }
  } else {
    std::ifstream in(config);
    if (!in) {
      throw std::invalid_argument("detector config file '" + config + "' cannot be read");
    }
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      lines.push_back(line.substr(0, line.find('#')));
      wheres.push_back("file '" + config + "' line " + std::to_string(n));
    }
  }
  std::vector<ConfigEntry> entries;
  std::set<std::string> seen;
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string line = Trim(lines[i]);
    if (line.empty()) continue;
    const size_t eq = line.find('=');
    if (eq == std::string::npos || Trim(line.substr(0, eq)).empty()) {
      throw std::invalid_argument(wheres[i] + ": expected 'key = value', got '" + line + "'");
    }
    ConfigEntry e{Trim(line.substr(0, eq)), Trim(line.substr(eq + 1)), wheres[i]};
    if (!seen.insert(e.key).second) {
      throw std::invalid_argument(e.where + ": key '" + e.key + "' given twice");
    }
    entries.push_back(std::move(e));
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
