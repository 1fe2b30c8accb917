#include "eval/effects/detection_latency.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ffd::eval {

void ValidateDetectionLatency(const DetectionLatencyParams& p) {
  const std::pair<const char*, double> fields[] = {
      {"inference", p.inference}, {"jitter", p.jitter}, {"transfer", p.transfer}};
  for (const auto& [key, v] : fields)
    if (!(v >= 0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("detection latency: ") + key +
                                  " must be finite and >= 0 s, got " + std::to_string(v));
}

}  // namespace ffd::eval
