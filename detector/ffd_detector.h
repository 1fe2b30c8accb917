// FFD as a Detector, weights from a safetensors file (safetensors.h), with two CPU backends:
//   dnn      (default) the BN-folded ONNX export (onnx_export.h), made in memory from the weights
//            and run through OpenCV's dnn module: the fast CPU path
//   libtorch the network of model.h in LibTorch eager mode
// Every query whose fruit probability reaches the threshold is returned (no NMS). Images of
// another size than the model's input are letterboxed into it (detector.h, FitLetterbox) and the
// boxes mapped back exactly.
// LibTorch and OpenCV stay behind a pimpl, out of this header.
#ifndef FFD_DETECTOR_FFD_DETECTOR_H_
#define FFD_DETECTOR_FFD_DETECTOR_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "detector/config.h"
#include "detector/detector.h"

namespace ffd::detector {

enum class FfdBackend { kDnn, kLibTorch };

struct FfdDetectorOptions {
  FfdBackend backend = FfdBackend::kDnn;  // config key backend = dnn | libtorch
  int threads = 0;  // config key threads: cv::setNumThreads / torch::set_num_threads; 0: default
};

// Parses DetectorSpec::config for `ffd` (detector_config.h): keys backend, threads.
FfdDetectorOptions ParseFfdDetectorConfig(const std::string& config);

class FfdDetector : public Detector {
 public:
  // Loads `weights_path`; throws std::invalid_argument naming the path when the file does not
  // exist, std::runtime_error (from LoadModel) when it is not valid FFD weights.
  FfdDetector(const std::string& weights_path, float score_threshold,
              const FfdDetectorOptions& options = {});
  ~FfdDetector() override;

  std::string name() const override { return "ffd"; }
  float score_threshold() const { return score_threshold_; }
  FfdBackend backend() const { return options_.backend; }

 protected:
  std::vector<Detection> DetectImpl(const Image& image) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  float score_threshold_;
  FfdDetectorOptions options_;
};

// Writes freshly initialised (untrained) FFD weights of `config`, the torch generator seeded with
// `seed`, to `path`: benchmarks and tests that need no trained model.
void WriteUntrainedFfdWeights(const std::string& path, uint64_t seed,
                              const ModelConfig& config = {});

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_FFD_DETECTOR_H_
