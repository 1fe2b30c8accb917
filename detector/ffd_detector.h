// FFD as a Detector: the network of model.h run in LibTorch eager mode on the CPU, weights from a
// safetensors file (safetensors.h). Every query whose fruit probability reaches the threshold is
// returned (DecodeDetections, no NMS). Images of another size than the model's input are resized
// bilinearly to it and the boxes scaled back. LibTorch stays behind a pimpl, out of this header.
#ifndef FFD_DETECTOR_FFD_DETECTOR_H_
#define FFD_DETECTOR_FFD_DETECTOR_H_

#include <memory>
#include <string>
#include <vector>

#include "detector/detector.h"

namespace ffd::detector {

class FfdDetector : public Detector {
 public:
  // Loads `weights_path`; throws std::invalid_argument naming the path when the file does not
  // exist, std::runtime_error (from LoadModel) when it is not valid FFD weights.
  FfdDetector(const std::string& weights_path, float score_threshold);
  ~FfdDetector() override;

  std::string name() const override { return "ffd"; }
  float score_threshold() const { return score_threshold_; }

 protected:
  std::vector<Detection> DetectImpl(const Image& image) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  float score_threshold_;
};

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_FFD_DETECTOR_H_
