#include "detector/config.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ffd::detector {
namespace {

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::string Format(int x) { return std::to_string(x); }
std::string Format(bool x) { return x ? "true" : "false"; }
std::string Format(const std::string& x) { return x; }
std::string Format(double x) {
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
}
std::string Format(const std::vector<int>& x) {
  std::string out;
  for (size_t i = 0; i < x.size(); ++i) out += (i ? "," : "") + std::to_string(x[i]);
  return out;
}

// Parse errors carry the context; `where` is "file:line: key 'k'".
[[noreturn]] void Bad(const std::string& where, const std::string& expected,
                      const std::string& got) {
  throw std::invalid_argument(where + ": expected " + expected + ", got '" + got + "'");
}
void Parse(const std::string& s, const std::string& where, int* out) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno == ERANGE || v < -2147483647L || v > 2147483647L) {
    Bad(where, "an integer", s);
  }
  *out = static_cast<int>(v);
}
void Parse(const std::string& s, const std::string& where, double* out) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || errno == ERANGE) Bad(where, "a number", s);
  *out = v;
}
void Parse(const std::string& s, const std::string& where, bool* out) {
  if (s == "true" || s == "1") {
    *out = true;
  } else if (s == "false" || s == "0") {
    *out = false;
  } else {
    Bad(where, "true or false", s);
  }
}
void Parse(const std::string& s, const std::string&, std::string* out) { *out = s; }
void Parse(const std::string& s, const std::string& where, std::vector<int>* out) {
  std::vector<int> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    int x = 0;
    Parse(Trim(item), where, &x);
    v.push_back(x);
  }
  if (v.empty()) Bad(where, "a comma-separated list of integers", s);
  *out = v;
}

struct Collector {
  KeyValues* out;
  template <typename T>
  void operator()(const char* key, const T& value) {
    out->emplace_back(key, Format(value));
  }
};

struct Setter {
  const std::string& key;
  const std::string& value;
  const std::string& where;
  bool found = false;
  template <typename T>
  void operator()(const char* k, T& field) {
    if (key == k) {
      Parse(value, where, &field);
      found = true;
    }
  }
};

struct KeyLister {
  std::string* out;
  template <typename T>
  void operator()(const char* k, const T&) {
    *out += (out->empty() ? "" : ", ") + std::string(k);
  }
};

void ApplyOne(const std::string& key, const std::string& value, const std::string& where,
              ModelConfig* model, TrainConfig* train) {
  if (model != nullptr) {
    Setter s{key, value, where};
    model->Visit(s);
    if (s.found) return;
  }
  if (train != nullptr) {
    Setter s{key, value, where};
    train->Visit(s);
    if (s.found) return;
  }
  std::string valid;
  KeyLister lister{&valid};
  if (model != nullptr) model->Visit(lister);
  if (train != nullptr) train->Visit(lister);
  throw std::invalid_argument(where + ": unknown key. Valid keys: " + valid);
}

void Require(bool ok, const std::string& key, const std::string& range, const std::string& got) {
  if (!ok)
    throw std::invalid_argument("config key '" + key + "' must be " + range + ", got " + got);
}

}  // namespace

std::vector<int> ModelConfig::StageStrides() const {
  std::vector<int> strides(backbone_layers.size(), 2);
  if (strides.empty()) return strides;
  int total = 1;
  for (int s : strides) total *= s;
  // Adjust from the final stage backwards until the product equals the tile size.
  for (int i = static_cast<int>(strides.size()) - 1; i >= 0 && total != tile_size; --i) {
    if (total > tile_size) {
      total /= strides[i];
      strides[i] = 1;
      if (total < tile_size) {
        strides[i] = tile_size / total;
        total = tile_size;
      }
    } else {
      strides[i] *= tile_size / total;
      total = tile_size;
    }
  }
  return strides;
}

ModelConfig::StageSampling ModelConfig::Sampling(size_t stage) const {
  const int stride = StageStrides().at(stage);
  StageSampling sampling;
  sampling.conv_stride = downsample == "conv" ? std::min(stride, 2) : 1;
  sampling.pool = stride / sampling.conv_stride;
  return sampling;
}

QueryLayout ModelConfig::Layout() const {
  QueryLayout layout;
  layout.image_width = image_width;
  layout.image_height = image_height;
  layout.tile_size = tile_size;
  layout.queries_per_tile = queries_per_tile;
  return layout;
}

void ModelConfig::Validate() const {
  Require(version == 1, "model.version", "1", std::to_string(version));
  Require(
      tile_size == 8 || tile_size == 16 || tile_size == 32 || tile_size == 64 || tile_size == 128,
      "model.tile_size", "one of 8, 16, 32, 64, 128", std::to_string(tile_size));
  Require(!backbone_layers.empty() && backbone_layers.size() == backbone_channels.size(),
          "model.backbone_layers", "non-empty and as long as model.backbone_channels",
          Format(backbone_layers) + " vs " + Format(backbone_channels));
  for (int n : backbone_layers)
    Require(n >= 1, "model.backbone_layers", ">= 1 each", Format(backbone_layers));
  for (int c : backbone_channels) {
    Require(c >= 1, "model.backbone_channels", ">= 1 each", Format(backbone_channels));
  }
  int total = 1;
  for (int s : StageStrides()) total *= s;
  Require(total == tile_size, "model.tile_size", "reachable by the stage strides",
          std::to_string(tile_size));
  Require(image_width > 0 && image_width % tile_size == 0, "model.image_width",
          "a positive multiple of model.tile_size", std::to_string(image_width));
  Require(image_height > 0 && image_height % tile_size == 0, "model.image_height",
          "a positive multiple of model.tile_size", std::to_string(image_height));
  Require(queries_per_tile >= 1 && queries_per_tile <= 256, "model.queries_per_tile", "in [1, 256]",
          std::to_string(queries_per_tile));
  Require(query_dim >= 4, "model.query_dim", ">= 4", std::to_string(query_dim));
  Require(lor_repeats >= 0, "model.lor_repeats", ">= 0", std::to_string(lor_repeats));
  Require(ccgc_expansion >= 1, "model.ccgc_expansion", ">= 1", std::to_string(ccgc_expansion));
  Require(ccgc_gate == "sigmoid" || ccgc_gate == "softmax", "model.ccgc_gate", "sigmoid or softmax",
          ccgc_gate);
  Require(downsample == "conv" || downsample == "pool", "model.downsample", "conv or pool",
          downsample);
  Require(box_ffn_layers >= 1, "model.box_ffn_layers", ">= 1", std::to_string(box_ffn_layers));
}

void TrainConfig::Validate() const {
  Require(version == 1, "version", "1", std::to_string(version));
  Require(epochs >= 1, "epochs", ">= 1", std::to_string(epochs));
  Require(max_iterations >= 0, "max_iterations", ">= 0", std::to_string(max_iterations));
  Require(time_budget_s >= 0, "time_budget_s", ">= 0", std::to_string(time_budget_s));
  Require(batch_size >= 1, "batch_size", ">= 1", std::to_string(batch_size));
  Require(lr > 0, "lr", "> 0", Format(lr));
  Require(min_lr >= 0 && min_lr <= lr, "min_lr", "in [0, lr]", Format(min_lr));
  Require(weight_decay >= 0, "weight_decay", ">= 0", Format(weight_decay));
  Require(adam_beta1 >= 0 && adam_beta1 < 1, "adam_beta1", "in [0, 1)", Format(adam_beta1));
  Require(adam_beta2 >= 0 && adam_beta2 < 1, "adam_beta2", "in [0, 1)", Format(adam_beta2));
  Require(background_weight > 0, "background_weight", "> 0", Format(background_weight));
  Require(box_weight >= 0, "box_weight", ">= 0", Format(box_weight));
  Require(smooth_l1_beta > 0, "smooth_l1_beta", "> 0", Format(smooth_l1_beta));
  Require(matcher == "tiled" || matcher == "global", "matcher", "tiled or global", matcher);
  Require(augment_colour_p >= 0 && augment_colour_p <= 1, "augment_colour_p", "in [0, 1]",
          Format(augment_colour_p));
  Require(augment_rotate_deg >= 0 && augment_rotate_deg <= 180, "augment_rotate_deg", "in [0, 180]",
          Format(augment_rotate_deg));
  Require(augment_translate_px >= 0, "augment_translate_px", ">= 0", Format(augment_translate_px));
  Require(augment_scale >= 0 && augment_scale < 1, "augment_scale", "in [0, 1)",
          Format(augment_scale));
  Require(augment_sensor_p >= 0 && augment_sensor_p <= 1, "augment_sensor_p", "in [0, 1]",
          Format(augment_sensor_p));
  Require(augment_blur_px >= 0 && augment_blur_px <= 10, "augment_blur_px", "in [0, 10]",
          Format(augment_blur_px));
  Require(augment_motion_px >= 0 && augment_motion_px <= 30, "augment_motion_px", "in [0, 30]",
          Format(augment_motion_px));
  Require(augment_exposure_stops >= 0 && augment_exposure_stops <= 3, "augment_exposure_stops",
          "in [0, 3]", Format(augment_exposure_stops));
  Require(augment_noise_dn >= 0 && augment_noise_dn <= 64, "augment_noise_dn", "in [0, 64]",
          Format(augment_noise_dn));
  Require(augment_jpeg_quality_min >= 1 && augment_jpeg_quality_min <= 95,
          "augment_jpeg_quality_min", "in [1, 95]", std::to_string(augment_jpeg_quality_min));
  Require(synthesis_p >= 0 && synthesis_p <= 1, "synthesis_p", "in [0, 1]", Format(synthesis_p));
  Require(synthesis_max_instances >= 1, "synthesis_max_instances", ">= 1",
          std::to_string(synthesis_max_instances));
  Require(val_every >= 0, "val_every", ">= 0", std::to_string(val_every));
  Require(checkpoint_every >= 0, "checkpoint_every", ">= 0", std::to_string(checkpoint_every));
  Require(threads >= 0, "threads", ">= 0", std::to_string(threads));
  Require(data_threads >= 0 && data_threads <= 256, "data_threads", "0 to 256",
          std::to_string(data_threads));
}

KeyValues ToKeyValues(const ModelConfig& config) {
  KeyValues kv;
  Collector c{&kv};
  ModelConfig copy = config;
  copy.Visit(c);
  return kv;
}

KeyValues ToKeyValues(const TrainConfig& config) {
  KeyValues kv;
  Collector c{&kv};
  TrainConfig copy = config;
  copy.Visit(c);
  return kv;
}

void ApplyConfigText(const std::string& text, const std::string& source, ModelConfig* model,
                     TrainConfig* train) {
  std::stringstream ss(text);
  std::string line;
  int line_no = 0;
  while (std::getline(ss, line)) {
    ++line_no;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    line = Trim(line);
    if (line.empty()) continue;
    const std::string where_line = source + ":" + std::to_string(line_no);
    const size_t eq = line.find('=');
    if (eq == std::string::npos) {
      throw std::invalid_argument(where_line + ": expected 'key = value', got '" + line + "'");
    }
    const std::string key = Trim(line.substr(0, eq));
    ApplyOne(key, Trim(line.substr(eq + 1)), where_line + ": key '" + key + "'", model, train);
  }
  try {
    if (model != nullptr) model->Validate();
    if (train != nullptr) train->Validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
}

void LoadConfigFile(const std::string& path, ModelConfig* model, TrainConfig* train) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot open config file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  ApplyConfigText(ss.str(), path, model, train);
}

void ApplyOverride(const std::string& key_equals_value, ModelConfig* model, TrainConfig* train) {
  ApplyConfigText(key_equals_value, "command line", model, train);
}

ModelConfig ModelConfigFromKeyValues(const KeyValues& kv, const std::string& source) {
  ModelConfig config;
  KeyValues expected = ToKeyValues(config);
  for (const auto& [key, unused] : expected) {
    bool present = false;
    for (const auto& [k, v] : kv) {
      if (k == key) {
        ApplyOne(k, v, source + ": key '" + k + "'", &config, nullptr);
        present = true;
      }
    }
    // Files written before model.downsample existed pooled after every stage.
    if (!present && key == "model.downsample") {
      config.downsample = "pool";
      present = true;
    }
    if (!present) throw std::invalid_argument(source + ": missing config key '" + key + "'");
  }
  try {
    config.Validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  return config;
}

std::vector<std::string> DiffConfigs(const ModelConfig& a, const ModelConfig& b) {
  const KeyValues ka = ToKeyValues(a), kb = ToKeyValues(b);
  std::vector<std::string> diff;
  for (size_t i = 0; i < ka.size(); ++i) {
    if (ka[i].second != kb[i].second) {
      diff.push_back(ka[i].first + ": " + ka[i].second + " vs " + kb[i].second);
    }
  }
  return diff;
}

std::string FormatConfig(const ModelConfig& model, const TrainConfig& train) {
  std::string out = "# FFD configuration (docs/detector.md). key = value, '#' comments.\n";
  for (const auto& [k, v] : ToKeyValues(model)) out += k + " = " + v + "\n";
  for (const auto& [k, v] : ToKeyValues(train)) out += k + " = " + v + "\n";
  return out;
}

}  // namespace ffd::detector
