#include "detector/ffd_detector.h"

#include <torch/torch.h>

#include <filesystem>
#include <stdexcept>

#include "detector/detector_config.h"
#include "detector/model.h"
#include "detector/onnx_detector.h"
#include "detector/onnx_export.h"
#include "detector/safetensors.h"

namespace ffd::detector {

FfdDetectorOptions ParseFfdDetectorConfig(const std::string& config) {
  FfdDetectorOptions options;
  for (const ConfigEntry& e : ReadDetectorConfig(config)) {
    if (e.key == "backend") {
      options.backend =
          ConfigChoice(e, {"dnn", "libtorch"}) == "dnn" ? FfdBackend::kDnn : FfdBackend::kLibTorch;
    } else if (e.key == "threads") {
      options.threads = ConfigInt(e, 0, 1024);
    } else {
      ThrowUnknownKey(e, "ffd", {"backend", "threads"});
    }
  }
  return options;
}

struct FfdDetector::Impl {
  FfdModel model{nullptr};            // libtorch backend
  std::unique_ptr<OnnxDetector> dnn;  // dnn backend
  QueryLayout layout;
};

FfdDetector::FfdDetector(const std::string& weights_path, float score_threshold,
                         const FfdDetectorOptions& options)
    : impl_(std::make_unique<Impl>()), score_threshold_(score_threshold), options_(options) {
  if (weights_path.empty()) {
    throw std::invalid_argument("detector 'ffd': needs a weights file (*.safetensors), none given");
  }
  if (!std::filesystem::is_regular_file(weights_path)) {
    throw std::invalid_argument("detector 'ffd': weights file '" + weights_path +
                                "' does not exist or is not a file");
  }
  if (options.backend == FfdBackend::kDnn) {
    OnnxDetectorConfig config;  // layout ffd, input 0..255 RGB, size as exported
    config.threads = options.threads;
    impl_->dnn = std::make_unique<OnnxDetector>(ExportFfdOnnx(weights_path),
                                                "ONNX export of '" + weights_path + "'", config,
                                                score_threshold, "ffd");
    return;
  }
  if (options.threads > 0) torch::set_num_threads(options.threads);
  impl_->model = LoadModel(weights_path);
  impl_->model->eval();
  impl_->layout = impl_->model->config().Layout();
}

FfdDetector::~FfdDetector() = default;

std::vector<Detection> FfdDetector::DetectImpl(const Image& image) {
  if (impl_->dnn) return impl_->dnn->Detect(image);
  torch::NoGradGuard no_grad;
  const QueryLayout& layout = impl_->layout;
  // [1, H, W, 3] uint8 view of the caller's pixels (not written).
  const torch::Tensor rgb = torch::from_blob(
      const_cast<uint8_t*>(image.rgb), {1, image.height, image.width, 3},
      {static_cast<int64_t>(image.height) * image.RowBytes(), image.RowBytes(), 3, 1},
      torch::kUInt8);
  const Letterbox fit =
      FitLetterbox(image.width, image.height, layout.image_width, layout.image_height);
  torch::Tensor pixels = rgb;  // [1, H, W, 3] uint8 at the network's input size
  if (!fit.identity()) {
    namespace F = torch::nn::functional;
    const torch::Tensor scaled =
        F::interpolate(rgb.permute({0, 3, 1, 2}).to(torch::kFloat32),
                       F::InterpolateFuncOptions()
                           .size(std::vector<int64_t>{fit.scaled_height, fit.scaled_width})
                           .mode(torch::kBilinear)
                           .align_corners(false))
            .round()
            .clamp(0, 255)
            .to(torch::kUInt8)
            .permute({0, 2, 3, 1});
    pixels =
        torch::full({1, layout.image_height, layout.image_width, 3}, kLetterboxGrey, torch::kUInt8);
    pixels.slice(1, fit.offset_y, fit.offset_y + fit.scaled_height)
        .slice(2, fit.offset_x, fit.offset_x + fit.scaled_width)
        .copy_(scaled);
  }
  const ModelOutput output = impl_->model->forward(PreprocessImages(pixels));
  return FromLetterbox(DecodeDetections(output, layout, score_threshold_).at(0), fit);
}

void WriteUntrainedFfdWeights(const std::string& path, uint64_t seed, const ModelConfig& config) {
  torch::manual_seed(seed);
  FfdModel model(config);
  SaveModel(path, model, {{"note", "untrained, torch seed " + std::to_string(seed)}});
}

}  // namespace ffd::detector
