// The FFD network (paper, "Fast Fruit Detector"): VGG-BN backbone, LOR module (query
// transformation + cross-channel global context, repeated), delineation into the query matrix,
// FFN_c and FFN_b shared by all queries. Query order is QueryLayout's (query_layout.h).
#ifndef FFD_DETECTOR_MODEL_H_
#define FFD_DETECTOR_MODEL_H_

#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <vector>

#include "common/box.h"
#include "detector/box_codec.h"
#include "detector/config.h"

namespace ffd::detector {

constexpr int64_t kBackgroundClass = 0;
constexpr int64_t kFruitClass = 1;
constexpr int64_t kNumClasses = 2;

struct ModelOutput {
  torch::Tensor logits;  // [B, Nq, 2] class logits, background / fruit
  torch::Tensor boxes;   // [B, Nq, 4] cx cy log_w log_h, relative to each query's tile
};

class FfdModelImpl : public torch::nn::Module {
 public:
  explicit FfdModelImpl(const ModelConfig& config);

  // images: [B, 3, H, W] float from PreprocessImages, H x W = config image size.
  ModelOutput forward(const torch::Tensor& images);

  const ModelConfig& config() const { return config_; }
  // Per-stage intermediate shapes and parameter counts, for ModelSummary.
  std::string Summary();

 private:
  torch::Tensor Lor(torch::Tensor t);  // [B, N_g*d, H_o, W_o] -> same

  ModelConfig config_;
  torch::nn::ModuleList stages_{nullptr};        // backbone: conv3x3-BN-ReLU x n, max-pool
  torch::nn::Conv2d to_queries_{nullptr};        // 1x1, C -> d*N_g
  torch::nn::ModuleList qt_{nullptr};            // 1x1, d*N_g -> d*N_g
  torch::nn::ModuleList ccgc_expand_{nullptr};   // 1x1, d*N_g -> r*d*N_g
  torch::nn::ModuleList ccgc_squeeze_{nullptr};  // 1x1, r*d*N_g -> d*N_g
  torch::nn::Linear ffn_c_{nullptr};             // d -> 2
  torch::nn::Sequential ffn_b_{nullptr};         // d -> d (ReLU) ... -> 4
};
TORCH_MODULE(FfdModel);

// Delineation: [B, N_g * d, H_o, W_o] -> query matrix [B, N_q, d] in QueryLayout order
// (channel = slot * d + j, query = tile * N_g + slot, tile row-major).
torch::Tensor Delineate(const torch::Tensor& t, int64_t queries_per_tile, int64_t query_dim);

// [B, H, W, 3] uint8 RGB -> [B, 3, H, W] float, (x / 255 - 0.5) / 0.25.
torch::Tensor PreprocessImages(const torch::Tensor& rgb_u8);

// [Nq, 2] top-left corner (x, y) of each query's tile, px, float32.
torch::Tensor QueryTileOrigins(const QueryLayout& layout);

// Tensor form of DecodeBox: [B, Nq, 4] cx cy log_w log_h -> [B, Nq, 4] x0 y0 x1 y1 px.
torch::Tensor DecodeBoxes(const torch::Tensor& encoded, const QueryLayout& layout);

// All queries whose fruit probability reaches min_score, per image, decoded (no NMS).
std::vector<std::vector<Detection>> DecodeDetections(const ModelOutput& output,
                                                     const QueryLayout& layout, float min_score);

int64_t CountParameters(const torch::nn::Module& module);

// Model summary: config, per-layer output shapes at the configured input size, parameter count.
std::string ModelSummary(FfdModel& model);

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_MODEL_H_
