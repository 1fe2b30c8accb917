// The oracle: a "detector" that returns ground truth, for isolating the controller from detection
// errors. Only eval/ has ground truth (scenes::Label of the rendered frame), so eval hands the
// frame's boxes to the oracle with SetGroundTruth before each Detect; detector/ itself never sees
// the simulator. uses_ground_truth() is true, and every result must label the oracle as such.
#ifndef FFD_DETECTOR_ORACLE_DETECTOR_H_
#define FFD_DETECTOR_ORACLE_DETECTOR_H_

#include <string>
#include <utility>
#include <vector>

#include "detector/detector.h"

namespace ffd::detector {

class OracleDetector : public Detector {
 public:
  std::string name() const override { return "oracle"; }
  bool uses_ground_truth() const override { return true; }

  // The boxes the next Detect calls return, unchanged (score 1 is the convention for labels).
  // They stay until replaced: set them for every frame.
  void SetGroundTruth(std::vector<Detection> ground_truth) {
    ground_truth_ = std::move(ground_truth);
  }

 protected:
  std::vector<Detection> DetectImpl(const Image& image) override;

 private:
  std::vector<Detection> ground_truth_;
};

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_ORACLE_DETECTOR_H_
