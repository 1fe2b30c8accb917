#include "detector/oracle_detector.h"

#include <cmath>

#include "detector/detector_config.h"

namespace ffd::detector {

double ParseOracleDetectorConfig(const std::string& config) {
  double recall = 1.0;
  for (const ConfigEntry& e : ReadDetectorConfig(config)) {
    if (e.key != "recall") ThrowUnknownKey(e, "oracle", {"recall"});
    recall = ConfigDouble(e, 0, 1);
  }
  return recall;
}

OracleDetector::OracleDetector(double recall) : recall_(recall) {}

std::vector<Detection> OracleDetector::DetectImpl(const Image& /*image*/) {
  if (recall_ >= 1) return ground_truth_;
  std::vector<Detection> kept;
  for (const Detection& d : ground_truth_) {
    const long long k = boxes_seen_++;
    if (std::floor((k + 1) * recall_) > std::floor(k * recall_)) kept.push_back(d);
  }
  return kept;
}

}  // namespace ffd::detector
