// Config of a registered detector (DetectorSpec::config): a flat YAML mapping in a file (the
// base's parser: lines, duplicate keys), or `key=value` pairs inline, separated by `;`, when the
// string contains '=' (handy on a command line: "backend=libtorch"). Values are parsed by the
// detector that owns the keys; every error names the file or inline text, the key, the value and
// what was expected.
#ifndef FFD_DETECTOR_DETECTOR_CONFIG_H_
#define FFD_DETECTOR_DETECTOR_CONFIG_H_

#include <string>
#include <vector>

namespace ffd::detector {

struct ConfigEntry {
  std::string key;
  std::string value;
  std::string where;  // "x.yaml:3" or "config 'a=1;b=2'", for errors
};

// Whether `config` is inline pairs rather than a file name (the one rule; scenario loaders use it
// to resolve only file names against their folder). Header-only: no link dependency.
inline bool IsInlineDetectorConfig(const std::string& config) {
  return config.find('=') != std::string::npos;
}

// Empty `config`: no entries. Throws std::invalid_argument when a file cannot be read or is not a
// flat mapping, when an inline pair is not `key=value`, and for a key given twice.
std::vector<ConfigEntry> ReadDetectorConfig(const std::string& config);

// Typed values; each throws std::invalid_argument "<where>: key = 'value': expected ...".
int ConfigInt(const ConfigEntry& e, int min, int max);
double ConfigDouble(const ConfigEntry& e, double min, double max);
std::vector<double> ConfigDoubles(const ConfigEntry& e, size_t count);
std::string ConfigChoice(const ConfigEntry& e, const std::vector<std::string>& choices);
// Throws "<where>: unknown key 'k' for detector 'name'; valid keys: a, b, c".
[[noreturn]] void ThrowUnknownKey(const ConfigEntry& e, const std::string& detector,
                                  const std::vector<std::string>& valid);

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_DETECTOR_CONFIG_H_
