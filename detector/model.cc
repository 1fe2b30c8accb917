#include "detector/model.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace ffd::detector {
namespace {

std::string ShapeString(const torch::Tensor& t) {
  std::ostringstream os;
  os << "[";
  for (int64_t i = 0; i < t.dim(); ++i) os << (i ? ", " : "") << t.size(i);
  os << "]";
  return os.str();
}

torch::nn::Conv2d Conv1x1(int64_t in, int64_t out) {
  return torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, 1));
}

}  // namespace

FfdModelImpl::FfdModelImpl(const ModelConfig& config) : config_(config) {
  config_.Validate();
  stages_ = register_module("backbone", torch::nn::ModuleList());
  int64_t in = 3;
  for (size_t s = 0; s < config_.backbone_layers.size(); ++s) {
    torch::nn::Sequential stage;
    const int64_t out = config_.backbone_channels[s];
    const ModelConfig::StageSampling sampling = config_.Sampling(s);
    for (int l = 0; l < config_.backbone_layers[s]; ++l) {
      stage->push_back(torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, 3)
                                             .stride(l == 0 ? sampling.conv_stride : 1)
                                             .padding(1)
                                             .bias(false)));
      stage->push_back(torch::nn::BatchNorm2d(out));
      stage->push_back(torch::nn::ReLU());
      in = out;
    }
    if (sampling.pool > 1) stage->push_back(torch::nn::MaxPool2d(sampling.pool));
    stages_->push_back(stage);
  }
  const int64_t d = config_.query_dim;
  const int64_t c = d * config_.queries_per_tile;
  const int64_t r = config_.ccgc_expansion;
  to_queries_ = register_module("to_queries", Conv1x1(in, c));
  qt_ = register_module("qt", torch::nn::ModuleList());
  ccgc_expand_ = register_module("ccgc_expand", torch::nn::ModuleList());
  ccgc_squeeze_ = register_module("ccgc_squeeze", torch::nn::ModuleList());
  for (int i = 0; i < config_.lor_repeats; ++i) {
    qt_->push_back(Conv1x1(c, c));
    ccgc_expand_->push_back(Conv1x1(c, r * c));
    ccgc_squeeze_->push_back(Conv1x1(r * c, c));
  }
  ffn_c_ = register_module("ffn_c", torch::nn::Linear(d, kNumClasses));
  ffn_b_ = register_module("ffn_b", torch::nn::Sequential());
  for (int i = 0; i + 1 < config_.box_ffn_layers; ++i) {
    ffn_b_->push_back(torch::nn::Linear(d, d));
    ffn_b_->push_back(torch::nn::ReLU());
  }
  torch::nn::Linear box_out(d, 4);
  ffn_b_->push_back(box_out);

  // Start near "background everywhere" and boxes at the tile centre of a small fruit, so early
  // iterations do not swamp the matcher with large box errors.
  torch::NoGradGuard no_grad;
  const double prior = 0.05;
  ffn_c_->bias.zero_();
  ffn_c_->bias[kFruitClass].fill_(std::log(prior / (1.0 - prior)));
  box_out->weight.mul_(0.1);
  box_out->bias[0].fill_(0.5);
  box_out->bias[1].fill_(0.5);
  box_out->bias[2].fill_(std::log(16.0 / config_.image_width));
  box_out->bias[3].fill_(std::log(16.0 / config_.image_height));
}

torch::Tensor FfdModelImpl::Lor(torch::Tensor t) {
  for (int i = 0; i < config_.lor_repeats; ++i) {
    // QT: T_qt = ReLU(conv1x1(T) + T).
    t = torch::relu(qt_[i]->as<torch::nn::Conv2d>()->forward(t) + t);
    // CCGC: z = GAP(T_qt); gate = act(squeeze(ReLU(expand(z)))); T = T_qt * gate.
    torch::Tensor z = t.mean({2, 3}, /*keepdim=*/true);  // [B, C, 1, 1]
    z = torch::relu(ccgc_expand_[i]->as<torch::nn::Conv2d>()->forward(z));
    z = ccgc_squeeze_[i]->as<torch::nn::Conv2d>()->forward(z);
    z = config_.ccgc_gate == "softmax" ? torch::softmax(z, 1) : torch::sigmoid(z);
    t = t * z;
  }
  return t;
}

ModelOutput FfdModelImpl::forward(const torch::Tensor& images) {
  TORCH_CHECK(images.dim() == 4 && images.size(1) == 3 && images.size(2) == config_.image_height &&
                  images.size(3) == config_.image_width,
              "FfdModel: expected images [B, 3, ", config_.image_height, ", ", config_.image_width,
              "], got ", images.sizes());
  torch::Tensor t = images;
  for (const auto& stage : *stages_) t = stage->as<torch::nn::Sequential>()->forward(t);
  t = Lor(to_queries_->forward(t));  // [B, N_g*d, H_o, W_o]
  const torch::Tensor q = Delineate(t, config_.queries_per_tile, config_.query_dim);  // [B, Nq, d]
  return {ffn_c_->forward(q), ffn_b_->forward(q)};
}

std::string FfdModelImpl::Summary() {
  std::ostringstream os;
  const bool was_training = is_training();
  eval();
  torch::NoGradGuard no_grad;
  torch::Tensor t = torch::zeros({1, 3, config_.image_height, config_.image_width});
  os << "  input                                   " << ShapeString(t) << "\n";
  for (size_t s = 0; s < stages_->size(); ++s) {
    t = stages_[s]->as<torch::nn::Sequential>()->forward(t);
    const ModelConfig::StageSampling sampling = config_.Sampling(s);
    char line[160];
    std::snprintf(line, sizeof(line), "  backbone.%zu  %d x conv3x3-BN-ReLU, stride %d, pool %d ",
                  s, config_.backbone_layers[s], sampling.conv_stride, sampling.pool);
    os << line << ShapeString(t) << "  params " << CountParameters(*stages_[s]) << "\n";
  }
  t = to_queries_->forward(t);
  os << "  to_queries  conv1x1 -> d*N_g              " << ShapeString(t) << "  params "
     << CountParameters(*to_queries_) << "\n";
  int64_t lor_params = 0;
  for (int i = 0; i < config_.lor_repeats; ++i) {
    lor_params += CountParameters(*qt_[i]) + CountParameters(*ccgc_expand_[i]) +
                  CountParameters(*ccgc_squeeze_[i]);
  }
  t = Lor(t);
  os << "  lor         " << config_.lor_repeats << " x (QT + CCGC r=" << config_.ccgc_expansion
     << ", " << config_.ccgc_gate << ")    " << ShapeString(t) << "  params " << lor_params << "\n";
  const ModelOutput out = forward(torch::zeros({1, 3, config_.image_height, config_.image_width}));
  os << "  delineation query matrix                  [1, " << out.logits.size(1) << ", "
     << config_.query_dim << "]\n";
  os << "  ffn_c       linear d -> 2                 " << ShapeString(out.logits) << "  params "
     << CountParameters(*ffn_c_) << "\n";
  os << "  ffn_b       " << config_.box_ffn_layers << " linear layers, ReLU       "
     << ShapeString(out.boxes) << "  params " << CountParameters(*ffn_b_) << "\n";
  if (was_training) train();
  return os.str();
}

torch::Tensor Delineate(const torch::Tensor& t, int64_t queries_per_tile, int64_t query_dim) {
  TORCH_CHECK(t.dim() == 4 && t.size(1) == queries_per_tile * query_dim, "Delineate: expected [B, ",
              queries_per_tile * query_dim, ", H_o, W_o], got ", t.sizes());
  const int64_t b = t.size(0), h_o = t.size(2), w_o = t.size(3);
  return t.view({b, queries_per_tile, query_dim, h_o, w_o})
      .permute({0, 3, 4, 1, 2})
      .reshape({b, h_o * w_o * queries_per_tile, query_dim});
}

torch::Tensor PreprocessImages(const torch::Tensor& rgb_u8) {
  TORCH_CHECK(rgb_u8.dim() == 4 && rgb_u8.size(3) == 3 && rgb_u8.scalar_type() == torch::kUInt8,
              "PreprocessImages: expected [B, H, W, 3] uint8, got ", rgb_u8.sizes(), " ",
              rgb_u8.scalar_type());
  return (rgb_u8.permute({0, 3, 1, 2}).to(torch::kFloat32).div(255.0).sub(0.5).div(0.25))
      .contiguous();
}

torch::Tensor QueryTileOrigins(const QueryLayout& layout) {
  torch::Tensor origins = torch::empty({layout.NumQueries(), 2}, torch::kFloat32);
  auto a = origins.accessor<float, 2>();
  for (int q = 0; q < layout.NumQueries(); ++q) {
    a[q][0] = layout.TileOriginX(layout.TileOfQuery(q));
    a[q][1] = layout.TileOriginY(layout.TileOfQuery(q));
  }
  return origins;
}

torch::Tensor DecodeBoxes(const torch::Tensor& encoded, const QueryLayout& layout) {
  TORCH_CHECK(encoded.dim() == 3 && encoded.size(1) == layout.NumQueries() && encoded.size(2) == 4,
              "DecodeBoxes: expected [B, ", layout.NumQueries(), ", 4], got ", encoded.sizes());
  const torch::Tensor origins = QueryTileOrigins(layout).to(encoded.device());  // [Nq, 2]
  const torch::Tensor centre = encoded.slice(2, 0, 2) * layout.tile_size + origins;
  const torch::Tensor image_size = torch::tensor(
      {static_cast<float>(layout.image_width), static_cast<float>(layout.image_height)},
      encoded.options());
  const torch::Tensor size = torch::exp(encoded.slice(2, 2, 4)) * image_size;
  return torch::cat({centre - 0.5 * size, centre + 0.5 * size}, 2);
}

std::vector<std::vector<Detection>> DecodeDetections(const ModelOutput& output,
                                                     const QueryLayout& layout, float min_score) {
  const torch::Tensor scores =
      torch::softmax(output.logits.detach().to(torch::kCPU).to(torch::kFloat32), 2)
          .select(2, kFruitClass)
          .contiguous();  // [B, Nq]
  const torch::Tensor boxes =
      DecodeBoxes(output.boxes.detach().to(torch::kCPU).to(torch::kFloat32), layout).contiguous();
  auto s = scores.accessor<float, 2>();
  auto b = boxes.accessor<float, 3>();
  std::vector<std::vector<Detection>> result(static_cast<size_t>(scores.size(0)));
  for (int64_t i = 0; i < scores.size(0); ++i) {
    for (int64_t q = 0; q < scores.size(1); ++q) {
      if (s[i][q] < min_score) continue;
      result[i].push_back({{b[i][q][0], b[i][q][1], b[i][q][2], b[i][q][3]}, s[i][q]});
    }
  }
  return result;
}

int64_t CountParameters(const torch::nn::Module& module) {
  int64_t n = 0;
  for (const auto& p : module.parameters()) n += p.numel();
  return n;
}

std::string ModelSummary(FfdModel& model) {
  const ModelConfig& c = model->config();
  const QueryLayout layout = c.Layout();
  std::ostringstream os;
  os << "FFD model: input " << c.image_width << "x" << c.image_height << ", tile " << c.tile_size
     << " px (" << layout.GridWidth() << "x" << layout.GridHeight() << " = " << layout.NumTiles()
     << " tiles), N_g = " << c.queries_per_tile << ", N_q = " << layout.NumQueries()
     << ", d = " << c.query_dim << ", r = " << c.ccgc_expansion << "\n";
  os << model->Summary();
  os << "  total parameters: " << CountParameters(*model) << "\n";
  return os.str();
}

}  // namespace ffd::detector
