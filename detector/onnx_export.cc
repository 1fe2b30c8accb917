#include "detector/onnx_export.h"

#include <torch/torch.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include "common/file_io.h"
#include "detector/model.h"
#include "detector/onnx_proto.h"
#include "detector/safetensors.h"

namespace ffd::detector {
namespace {

using onnx::Attribute;

std::vector<float> ToVector(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kCPU).to(torch::kFloat32).contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

// Builds the node list; every value gets a fresh name "<op>_<n>".
class GraphBuilder {
 public:
  std::string Const(const std::string& name, std::vector<int64_t> dims, std::vector<float> data) {
    onnx::Initializer t;
    t.name = name;
    t.dims = std::move(dims);
    t.data = std::move(data);
    model_.initializers.push_back(std::move(t));
    return name;
  }
  std::string ConstInt64(const std::string& name, std::vector<int64_t> data) {
    onnx::Initializer t;
    t.name = name;
    t.dims = {static_cast<int64_t>(data.size())};
    t.int64_data = std::move(data);
    t.is_int64 = true;
    model_.initializers.push_back(std::move(t));
    return name;
  }
  // Adds a node; returns its output's name (`output` if given, else a fresh one).
  std::string Op(const std::string& op, std::vector<std::string> inputs,
                 std::vector<Attribute> attributes = {}, std::string output = "") {
    const std::string id = op + "_" + std::to_string(model_.nodes.size());
    if (output.empty()) output = id;
    model_.nodes.push_back({op, std::move(inputs), {output}, std::move(attributes), id});
    return output;
  }
  // Conv with weight [out, in / group, k, k] and bias [out].
  std::string Conv(const std::string& x, const std::string& name, std::vector<float> weight,
                   std::vector<float> bias, int64_t out, int64_t in, int64_t k, int64_t group = 1,
                   int64_t stride = 1) {
    const std::string w = Const(name + ".weight", {out, in / group, k, k}, std::move(weight));
    const std::string b = Const(name + ".bias", {out}, std::move(bias));
    const int64_t pad = k / 2;
    return Op(
        "Conv", {x, w, b},
        {Attribute::Ints("kernel_shape", {k, k}), Attribute::Ints("pads", {pad, pad, pad, pad}),
         Attribute::Ints("strides", {stride, stride}), Attribute::Ints("dilations", {1, 1}),
         Attribute::Int("group", group)});
  }
  onnx::Model& model() { return model_; }

 private:
  onnx::Model model_;
};

class FfdExporter {
 public:
  explicit FfdExporter(FfdModel& model) : config_(model->config()) {
    for (const auto& p : model->named_parameters()) tensors_[p.key()] = p.value();
    for (const auto& b : model->named_buffers()) tensors_[b.key()] = b.value();
    for (const auto& m : model->named_modules()) {
      if (const auto* bn = m.value()->as<torch::nn::BatchNorm2d>()) {
        bn_eps_[m.key()] = bn->options.eps();
      }
    }
  }

  onnx::Model Build() {
    const QueryLayout layout = config_.Layout();
    std::string x = "images";
    // PreprocessImages: (x / 255 - 0.5) / 0.25 = x / 63.75 - 2. Kept as graph ops, not folded
    // into the first conv, because its zero padding would then pad with -2.
    x = g_.Op("Mul", {x, g_.Const("input_scale", {1}, {1.0f / 63.75f})});
    x = g_.Op("Add", {x, g_.Const("input_shift", {1}, {-2.0f})});
    x = Backbone(x);
    const int64_t d = config_.query_dim, n_g = config_.queries_per_tile, c = d * n_g;
    x = g_.Conv(x, "to_queries", Get("to_queries.weight"), Get("to_queries.bias"), c,
                config_.backbone_channels.back(), 1);
    x = Lor(x, c);
    const std::string scores = Scores(x, layout);
    const std::string boxes = Boxes(x, layout);
    (void)scores;
    (void)boxes;

    onnx::Model& m = g_.model();
    m.graph_name = "ffd";
    m.producer_version = "ffd-onnx 1";
    m.inputs = {{"images", {1, 3, config_.image_height, config_.image_width}}};
    m.outputs = {{"scores", {1, layout.NumQueries()}}, {"boxes", {1, layout.NumQueries(), 4}}};
    return std::move(m);
  }

 private:
  std::vector<float> Get(const std::string& name) const {
    const auto it = tensors_.find(name);
    if (it == tensors_.end()) throw std::logic_error("ONNX export: model has no tensor " + name);
    return ToVector(it->second);
  }

  // conv3x3 (no bias) + BN folded: w' = w * gamma / sqrt(var + eps), b' = beta - mean * that.
  std::string Backbone(std::string x) {
    int64_t in = 3;
    for (size_t s = 0; s < config_.backbone_layers.size(); ++s) {
      const int64_t out = config_.backbone_channels[s];
      const ModelConfig::StageSampling sampling = config_.Sampling(s);
      for (int l = 0; l < config_.backbone_layers[s]; ++l) {
        const std::string conv = "backbone." + std::to_string(s) + "." + std::to_string(3 * l);
        const std::string bn = "backbone." + std::to_string(s) + "." + std::to_string(3 * l + 1);
        std::vector<float> w = Get(conv + ".weight");
        const std::vector<float> gamma = Get(bn + ".weight"), beta = Get(bn + ".bias"),
                                 mean = Get(bn + ".running_mean"), var = Get(bn + ".running_var");
        const double eps = bn_eps_.at(bn);
        std::vector<float> b(static_cast<size_t>(out));
        const size_t per_out = w.size() / static_cast<size_t>(out);
        for (size_t o = 0; o < static_cast<size_t>(out); ++o) {
          const double scale = gamma[o] / std::sqrt(static_cast<double>(var[o]) + eps);
          for (size_t k = 0; k < per_out; ++k) {
            w[o * per_out + k] = static_cast<float>(w[o * per_out + k] * scale);
          }
          b[o] = static_cast<float>(beta[o] - mean[o] * scale);
        }
        x = g_.Op("Relu", {g_.Conv(x, conv, std::move(w), std::move(b), out, in, 3, 1,
                                   l == 0 ? sampling.conv_stride : 1)});
        in = out;
      }
      if (sampling.pool > 1) {
        x = g_.Op("MaxPool", {x},
                  {Attribute::Ints("kernel_shape", {sampling.pool, sampling.pool}),
                   Attribute::Ints("strides", {sampling.pool, sampling.pool}),
                   Attribute::Ints("pads", {0, 0, 0, 0})});
      }
    }
    return x;
  }

  std::string Lor(std::string t, int64_t c) {
    const int64_t r = config_.ccgc_expansion;
    for (int i = 0; i < config_.lor_repeats; ++i) {
      const std::string n = "." + std::to_string(i);
      const std::string qt =
          g_.Conv(t, "qt" + n, Get("qt" + n + ".weight"), Get("qt" + n + ".bias"), c, c, 1);
      t = g_.Op("Relu", {g_.Op("Add", {qt, t})});
      std::string z = g_.Op("GlobalAveragePool", {t});
      z = g_.Op("Relu", {g_.Conv(z, "ccgc_expand" + n, Get("ccgc_expand" + n + ".weight"),
                                 Get("ccgc_expand" + n + ".bias"), r * c, c, 1)});
      z = g_.Conv(z, "ccgc_squeeze" + n, Get("ccgc_squeeze" + n + ".weight"),
                  Get("ccgc_squeeze" + n + ".bias"), c, r * c, 1);
      z = config_.ccgc_gate == "softmax" ? g_.Op("Softmax", {z}, {Attribute::Int("axis", 1)})
                                         : g_.Op("Sigmoid", {z});
      t = g_.Op("Mul", {t, z});
    }
    return t;
  }

  // [1, C, H_o, W_o] with channel slot * k + j -> Transpose to [1, H_o, W_o, C] -> Reshape
  // `shape`: query-major order (tile row-major, then slot), as QueryLayout.
  std::string ToQueries(const std::string& x, std::vector<int64_t> shape,
                        const std::string& output) {
    const std::string nhwc = g_.Op("Transpose", {x}, {Attribute::Ints("perm", {0, 2, 3, 1})});
    const std::string shape_name = g_.ConstInt64(output + "_shape", std::move(shape));
    return g_.Op("Reshape", {nhwc, shape_name}, {}, output);
  }

  // FFN_c on every query as a grouped 1x1 conv (one group per slot); softmax over two classes is
  // sigmoid(fruit - background), so one conv gives the logit difference.
  std::string Scores(const std::string& t, const QueryLayout& layout) {
    const int64_t d = config_.query_dim, n_g = config_.queries_per_tile;
    const std::vector<float> w = Get("ffn_c.weight"), b = Get("ffn_c.bias");  // [2, d], [2]
    std::vector<float> dw(static_cast<size_t>(n_g * d)), db(static_cast<size_t>(n_g));
    for (int64_t s = 0; s < n_g; ++s) {
      for (int64_t j = 0; j < d; ++j) {
        dw[s * d + j] = w[kFruitClass * d + j] - w[kBackgroundClass * d + j];
      }
      db[s] = b[kFruitClass] - b[kBackgroundClass];
    }
    const std::string logit =
        g_.Conv(t, "ffn_c", std::move(dw), std::move(db), n_g, n_g * d, 1, n_g);
    return ToQueries(g_.Op("Sigmoid", {logit}), {1, layout.NumQueries()}, "scores");
  }

  // FFN_b as grouped 1x1 convs, then the paper's decoding in the conv layout (channel slot*4+c):
  //   P = tile size * (e_x, e_y, e_x, e_y)            (a conv: the scale folded into its weights)
  //   Q = (e_w, e_h, e_w, e_h) + log(W/2, H/2, W/2, H/2)  (a conv: the offset folded in its bias)
  //   boxes = P + sign * exp(Q) + tile origin, sign = (-1, -1, +1, +1)
  std::string Boxes(const std::string& t, const QueryLayout& layout) {
    const int64_t d = config_.query_dim, n_g = config_.queries_per_tile;
    std::string h = t;
    const int hidden = config_.box_ffn_layers - 1;
    for (int i = 0; i < hidden; ++i) {
      const std::string n = "ffn_b." + std::to_string(2 * i);
      const std::vector<float> w = Get(n + ".weight"), b = Get(n + ".bias");  // [d, d], [d]
      std::vector<float> gw, gb;
      for (int64_t s = 0; s < n_g; ++s) {
        gw.insert(gw.end(), w.begin(), w.end());
        gb.insert(gb.end(), b.begin(), b.end());
      }
      h = g_.Op("Relu", {g_.Conv(h, n, std::move(gw), std::move(gb), n_g * d, n_g * d, 1, n_g)});
    }
    const std::string last = "ffn_b." + std::to_string(2 * hidden);
    const std::vector<float> w = Get(last + ".weight"), b = Get(last + ".bias");  // [4, d], [4]
    const float tile = static_cast<float>(layout.tile_size);
    const float log_half[2] = {std::log(0.5f * static_cast<float>(layout.image_width)),
                               std::log(0.5f * static_cast<float>(layout.image_height))};
    std::vector<float> pw, pb, qw, qb;
    for (int64_t s = 0; s < n_g; ++s) {
      for (int c = 0; c < 4; ++c) {
        const int axis = c % 2;  // x or y
        for (int64_t j = 0; j < d; ++j) {
          pw.push_back(tile * w[axis * d + j]);
          qw.push_back(w[(2 + axis) * d + j]);
        }
        pb.push_back(tile * b[axis]);
        qb.push_back(b[2 + axis] + log_half[axis]);
      }
    }
    const int64_t out = 4 * n_g;
    const std::string p =
        g_.Conv(h, last + ".centre", std::move(pw), std::move(pb), out, n_g * d, 1, n_g);
    const std::string q =
        g_.Conv(h, last + ".log_half_size", std::move(qw), std::move(qb), out, n_g * d, 1, n_g);
    std::vector<float> sign;
    for (int64_t s = 0; s < n_g; ++s) sign.insert(sign.end(), {-1.f, -1.f, 1.f, 1.f});
    const std::string signed_half =
        g_.Op("Mul", {g_.Op("Exp", {q}), g_.Const("corner_sign", {1, out, 1, 1}, sign)});
    const int64_t h_o = layout.GridHeight(), w_o = layout.GridWidth();
    std::vector<float> origin(static_cast<size_t>(out * h_o * w_o));
    for (int64_t ch = 0; ch < out; ++ch) {
      for (int64_t ty = 0; ty < h_o; ++ty) {
        for (int64_t tx = 0; tx < w_o; ++tx) {
          origin[(ch * h_o + ty) * w_o + tx] =
              static_cast<float>((ch % 2 == 0 ? tx : ty) * layout.tile_size);
        }
      }
    }
    const std::string corners = g_.Op("Add", {g_.Op("Add", {p, signed_half}),
                                              g_.Const("tile_origin", {1, out, h_o, w_o}, origin)});
    return ToQueries(corners, {1, layout.NumQueries(), 4}, "boxes");
  }

  ModelConfig config_;
  std::map<std::string, torch::Tensor> tensors_;
  std::map<std::string, double> bn_eps_;
  GraphBuilder g_;
};

}  // namespace

std::string ExportFfdOnnx(const std::string& weights_path) {
  if (!std::filesystem::is_regular_file(weights_path)) {
    throw std::invalid_argument("weights file '" + weights_path +
                                "' does not exist or is not a file");
  }
  FfdModel model = LoadModel(weights_path);
  model->eval();
  return onnx::Serialize(FfdExporter(model).Build());
}

void WriteFfdOnnx(const std::string& weights_path, const std::string& out_path) {
  WriteFileAtomic(out_path, ExportFfdOnnx(weights_path));
}

}  // namespace ffd::detector
