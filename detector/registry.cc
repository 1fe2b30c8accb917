#include "detector/registry.h"

#include <algorithm>
#include <functional>
#include <stdexcept>
#include <utility>

#include "detector/color_detector.h"
#include "detector/ffd_detector.h"
#include "detector/onnx_detector.h"
#include "detector/oracle_detector.h"

namespace ffd::detector {
namespace {

using Factory = std::function<std::unique_ptr<Detector>(const DetectorSpec&)>;

// Detectors without a config file of their own yet reject one rather than ignore it.
void RequireNoConfig(const DetectorSpec& spec) {
  if (!spec.config.empty()) {
    throw std::invalid_argument("detector '" + spec.name + "' takes no config file, got '" +
                                spec.config + "'");
  }
}

// The one list of detectors, sorted by name.
const std::vector<std::pair<std::string, Factory>>& Registry() {
  static const auto* const registry = new std::vector<std::pair<std::string, Factory>>{
      {"color",
       [](const DetectorSpec& spec) -> std::unique_ptr<Detector> {
         RequireNoConfig(spec);
         return std::make_unique<ColorDetector>(ColorDetectorConfig{}, spec.score_threshold);
       }},
      {"ffd",
       [](const DetectorSpec& spec) -> std::unique_ptr<Detector> {
         return std::make_unique<FfdDetector>(spec.weights, spec.score_threshold,
                                              ParseFfdDetectorConfig(spec.config));
       }},
      {"onnx",
       [](const DetectorSpec& spec) -> std::unique_ptr<Detector> {
         const OnnxDetectorConfig config = ParseOnnxDetectorConfig(spec.config);
         return std::make_unique<OnnxDetector>(config.model.empty() ? spec.weights : config.model,
                                               config, spec.score_threshold);
       }},
      {"oracle",
       [](const DetectorSpec& spec) -> std::unique_ptr<Detector> {
         return std::make_unique<OracleDetector>(ParseOracleDetectorConfig(spec.config));
       }},
  };
  return *registry;
}

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

std::vector<std::string> RegisteredDetectors() {
  std::vector<std::string> names;
  for (const auto& entry : Registry()) names.push_back(entry.first);
  std::sort(names.begin(), names.end());
  return names;
}

std::unique_ptr<Detector> MakeDetector(const DetectorSpec& spec) {
  for (const auto& [name, factory] : Registry()) {
    if (name == spec.name) return factory(spec);
  }
  throw std::invalid_argument("unknown detector '" + spec.name +
                              "'; registered: " + Join(RegisteredDetectors()));
}

}  // namespace ffd::detector
