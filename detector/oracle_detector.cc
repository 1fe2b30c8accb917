#include "detector/oracle_detector.h"

namespace ffd::detector {

std::vector<Detection> OracleDetector::DetectImpl(const Image& /*image*/) { return ground_truth_; }

}  // namespace ffd::detector
