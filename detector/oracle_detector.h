// The oracle: a "detector" that returns ground truth, for isolating the controller from detection
// errors. Only eval/ has ground truth (scenes::Label of the rendered frame), so eval hands the
// frame's boxes to the oracle with SetGroundTruth before each Detect; detector/ itself never sees
// the simulator. uses_ground_truth() is true, and every result must label the oracle as such.
// Config key `recall` (0..1, default 1) makes it a deliberately imperfect oracle that returns that
// fraction of the boxes it is handed, spread evenly over the stream of boxes (box k of the stream
// is kept when floor((k + 1) * recall) > floor(k * recall)): the controller's sensitivity to missed
// fruit, or a planted detector regression for the CI gate.
#ifndef FFD_DETECTOR_ORACLE_DETECTOR_H_
#define FFD_DETECTOR_ORACLE_DETECTOR_H_

#include <string>
#include <utility>
#include <vector>

#include "detector/detector.h"

namespace ffd::detector {

class OracleDetector : public Detector {
 public:
  explicit OracleDetector(double recall = 1.0);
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
  double recall_;
  long long boxes_seen_ = 0;  // boxes handed to Detect so far, the stream `recall` thins
};

// Parses the oracle's config (detector_config.h): `recall`; returns the recall.
double ParseOracleDetectorConfig(const std::string& config);

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_ORACLE_DETECTOR_H_
