#include "detector/config.h"

#include <algorithm>
#include <climits>
#include <sstream>
#include <stdexcept>

#include "common/config_fields.h"

namespace ffd::detector {
namespace {

constexpr int64_t kBig = INT_MAX;  // "no upper bound" for counts and periods

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::string Format(double x) {
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
}
std::string Format(const std::vector<int64_t>& x) {
  std::string out;
  for (size_t i = 0; i < x.size(); ++i) out += (i ? "," : "") + std::to_string(x[i]);
  return out;
}
std::string Format(const std::vector<int>& x) {
  return Format(std::vector<int64_t>(x.begin(), x.end()));
}

// Both structs as one tree: training keys at the root, model keys under `model`.
VisitFn Both(ModelConfig* model, TrainConfig* train) {
  return [model, train](FieldVisitor& v) {
    if (train != nullptr) train->Visit(v);
    if (model != nullptr)
      v.Section("model", "the network (stored in every weights file)",
                [model](FieldVisitor& m) { model->Visit(m); });
  };
}

// The key/value form (weights metadata, overrides): dotted keys in visitor order, numbers at full
// precision, lists comma separated. A checkpoint resumes only when these strings match.
struct KeyValueWriter : FieldVisitor {
  KeyValues* out;
  std::string prefix;
  KeyValueWriter(KeyValues* o, std::string p) : out(o), prefix(std::move(p)) {}
  void Put(const char* key, std::string value) {
    out->emplace_back(prefix + key, std::move(value));
  }
  void Number(const char* key, double& v, double, double, const char*, const char*) override {
    Put(key, Format(v));
  }
  void OptNumber(const char* key, std::optional<double>& v, double, double, const char*,
                 const char*) override {
    Put(key, v ? Format(*v) : "");
  }
  void Integer(const char* key, int64_t& v, int64_t, int64_t, const char*) override {
    Put(key, std::to_string(v));
  }
  void Boolean(const char* key, bool& v, const char*) override { Put(key, v ? "true" : "false"); }
  void Text(const char* key, std::string& v, const std::vector<std::string>&,
            const char*) override {
    Put(key, v);
  }
  void Vec3(const char* key, std::array<double, 3>& v, double, double, const char*,
            const char*) override {
    Put(key, Format(v[0]) + "," + Format(v[1]) + "," + Format(v[2]));
  }
  void TextList(const char* key, std::vector<std::string>& v, const char*) override {
    std::string text;
    for (const std::string& s : v) text += (text.empty() ? "" : ",") + s;
    Put(key, text);
  }
  void IntegerList(const char* key, std::vector<int64_t>& v, int64_t, int64_t,
                   const char*) override {
    Put(key, Format(v));
  }
  void Section(const char* key, const char*, const VisitFn& body) override {
    KeyValueWriter child(out, prefix + key + ".");
    body(child);
  }
};

// Whether the dotted `key` names a list in `fields` (FieldsToJson), so that a key/value pair
// "2,2,3" becomes [2, 2, 3].
bool IsListKey(const nlohmann::json& fields, const std::string& key) {
  const nlohmann::json* j = &fields;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) {
    if (!j->is_object() || !j->contains(part)) return false;
    j = &j->at(part);
  }
  return j->is_array();
}

// The base reports bad input as ConfigError; this module's callers expect std::invalid_argument.
template <class F>
void AsInvalidArgument(const std::string& source, F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    throw std::invalid_argument(what.rfind(source, 0) == 0 ? what : source + ": " + what);
  }
}

void Require(bool ok, const std::string& key, const std::string& range, const std::string& got) {
  if (!ok)
    throw std::invalid_argument("config key '" + key + "' must be " + range + ", got " + got);
}

void ValidateBoth(const std::string& source, ModelConfig* model, TrainConfig* train) {
  try {
    if (model != nullptr) model->Validate();
    if (train != nullptr) train->Validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
}

}  // namespace

void ModelConfig::Visit(FieldVisitor& v) {
  IntField(v, "version", version, 1, 1, "config format version");
  IntField(v, "image_width", image_width, 1, 8192,
           "network input width, px (a multiple of tile_size)");
  IntField(v, "image_height", image_height, 1, 8192,
           "network input height, px (a multiple of tile_size)");
  IntListField(v, "backbone_layers", backbone_layers, 1, 64,
               "3x3 conv+BN+ReLU layers per stage (1 to 8 stages)");
  IntListField(v, "backbone_channels", backbone_channels, 1, 4096,
               "channels per stage (as many as backbone_layers)");
  IntField(v, "tile_size", tile_size, 8, 128, "px: 8, 16, 32, 64 or 128, the stages' total stride");
  IntField(v, "queries_per_tile", queries_per_tile, 1, 256, "N_g, queries per tile");
  IntField(v, "query_dim", query_dim, 4, 4096, "d, the query width");
  IntField(v, "lor_repeats", lor_repeats, 0, 64, "QT + CCGC blocks");
  IntField(v, "ccgc_expansion", ccgc_expansion, 1, 16, "r, the CCGC expansion");
  v.Text("ccgc_gate", ccgc_gate, {"sigmoid", "softmax"}, "CCGC gate (softmax: the ablation)");
  IntField(v, "box_ffn_layers", box_ffn_layers, 1, 16, "FFN_b depth (FFN_c has one layer)");
  v.Text("downsample", downsample, {"conv", "pool"},
         "conv: each stage's first conv is strided; pool: max-pool after the stage (older files)");
}

void TrainConfig::Visit(FieldVisitor& v) {
  IntField(v, "version", version, 1, 1, "config format version");
  v.Text("train_data", train_data, {}, "packed dataset(s), comma separated (docs/detector.md)");
  v.Text("val_data", val_data, {}, "validation packed dataset(s), comma separated; optional");
  v.Text("out_dir", out_dir, {}, "checkpoints, final weights and the log");
  IntField(v, "epochs", epochs, 1, kBig, "epochs to train");
  IntField(v, "max_iterations", max_iterations, 0, kBig,
           "> 0: stop after this many (overrides epochs)");
  IntField(v, "time_budget_s", time_budget_s, 0, kBig,
           "> 0: after 30 iterations, fix the run's length to what fits this many seconds");
  IntField(v, "batch_size", batch_size, 1, 1 << 20, "images per iteration");
  v.Number("lr", lr, 0, 100, "", "learning rate (> 0)");
  v.Number("min_lr", min_lr, 0, 100, "", "cosine annealing floor (at most lr)");
  v.Number("weight_decay", weight_decay, 0, 100, "", "AdamW weight decay");
  v.Number("adam_beta1", adam_beta1, 0, 1, "", "AdamW beta1 (< 1)");
  v.Number("adam_beta2", adam_beta2, 0, 1, "", "AdamW beta2 (< 1)");
  IntField(v, "seed", seed, 0, kBig, "initialisation, sample order and augmentation");
  v.Number("background_weight", background_weight, 0, 1e6, "",
           "CE weight of the background class (> 0; fruit has weight 1)");
  v.Number("box_weight", box_weight, 0, 1e6, "",
           "lambda in L = L_c + lambda L_b and the matching cost");
  v.Number("smooth_l1_beta", smooth_l1_beta, 0, 1e6, "", "beta of the smooth L1 loss (> 0)");
  v.Text("matcher", matcher, {"tiled", "global"}, "tiled Hungarian, or DETR-style global (timing)");
  v.Boolean("mirror", mirror, "horizontal flip with p = 0.5");
  v.Number("augment_colour_p", augment_colour_p, 0, 1, "",
           "hue/saturation/brightness/contrast perturbation probability");
  v.Number("augment_rotate_deg", augment_rotate_deg, 0, 180, "deg",
           "rotation in [-r, r], boxes recomputed from masks");
  v.Number("augment_translate_px", augment_translate_px, 0, 1e4, "px", "translation in [-t, t]");
  v.Number("augment_scale", augment_scale, 0, 1, "", "scale in [1 - s, 1 + s] (s < 1)");
  v.Number("augment_sensor_p", augment_sensor_p, 0, 1, "",
           "probability of each of blur, motion blur, exposure, noise and JPEG (0: off)");
  v.Number("augment_blur_px", augment_blur_px, 0, 10, "px", "lens blur sigma up to this");
  v.Number("augment_motion_px", augment_motion_px, 0, 30, "px", "motion blur length up to this");
  v.Number("augment_exposure_stops", augment_exposure_stops, 0, 3, "stops",
           "exposure change up to this");
  v.Number("augment_noise_dn", augment_noise_dn, 0, 64, "DN",
           "noise sigma at mid-grey up to this, of 255");
  IntField(v, "augment_jpeg_quality_min", augment_jpeg_quality_min, 1, 95, "lowest JPEG quality");
  v.Text("synthesis_bases", synthesis_bases, {},
         "packed fruit-free images: on-the-fly scene synthesis when set");
  v.Number("synthesis_p", synthesis_p, 0, 1, "", "probability a sample is a synthesized scene");
  IntField(v, "synthesis_max_instances", synthesis_max_instances, 1, 1 << 20, "N_max");
  IntField(v, "val_every", val_every, 0, kBig, "epochs between validations (0: never)");
  IntField(v, "checkpoint_every", checkpoint_every, 0, kBig,
           "epochs between checkpoints (0: only at the end)");
  v.Boolean("progress", progress, "progress bar on stderr");
  v.Text("device", device, {}, "cpu, cuda or cuda:N");
  IntField(v, "threads", threads, 0, 1024, "torch intra-op threads (0: torch's default)");
  IntField(v, "data_threads", data_threads, 0, 256,
           "threads preparing samples (0: the cores, at most 8)");
}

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
  ModelConfig copy = *this;
  AsInvalidArgument("config", [&] { CheckFields("config", Both(&copy, nullptr)); });
  Require(
      tile_size == 8 || tile_size == 16 || tile_size == 32 || tile_size == 64 || tile_size == 128,
      "model.tile_size", "one of 8, 16, 32, 64, 128", std::to_string(tile_size));
  // Bounded stages too: a weights file's metadata sizes the model before a byte of it is checked,
  // and one absurd file must not allocate gigabytes in an episode thread (docs/reliability.md).
  Require(!backbone_layers.empty() && backbone_layers.size() == backbone_channels.size() &&
              backbone_layers.size() <= 8,
          "model.backbone_layers", "1 to 8 stages, as many as model.backbone_channels",
          Format(backbone_layers) + " vs " + Format(backbone_channels));
  int total = 1;
  for (int s : StageStrides()) total *= s;
  Require(total == tile_size, "model.tile_size", "reachable by the stage strides",
          std::to_string(tile_size));
  Require(image_width % tile_size == 0, "model.image_width", "a multiple of model.tile_size",
          std::to_string(image_width));
  Require(image_height % tile_size == 0, "model.image_height", "a multiple of model.tile_size",
          std::to_string(image_height));
}

void TrainConfig::Validate() const {
  TrainConfig copy = *this;
  AsInvalidArgument("config", [&] { CheckFields("config", Both(nullptr, &copy)); });
  // The open ends of the ranges, and the rule between two keys.
  Require(lr > 0, "lr", "> 0", Format(lr));
  Require(min_lr <= lr, "min_lr", "in [0, lr]", Format(min_lr));
  Require(adam_beta1 < 1, "adam_beta1", "in [0, 1)", Format(adam_beta1));
  Require(adam_beta2 < 1, "adam_beta2", "in [0, 1)", Format(adam_beta2));
  Require(background_weight > 0, "background_weight", "> 0", Format(background_weight));
  Require(smooth_l1_beta > 0, "smooth_l1_beta", "> 0", Format(smooth_l1_beta));
  Require(augment_scale < 1, "augment_scale", "in [0, 1)", Format(augment_scale));
}

KeyValues ToKeyValues(const ModelConfig& config) {
  KeyValues kv;
  ModelConfig copy = config;
  KeyValueWriter writer(&kv, "");
  Both(&copy, nullptr)(writer);
  return kv;
}

KeyValues ToKeyValues(const TrainConfig& config) {
  KeyValues kv;
  TrainConfig copy = config;
  KeyValueWriter writer(&kv, "");
  Both(nullptr, &copy)(writer);
  return kv;
}

void ApplyConfigText(const std::string& text, const std::string& source, ModelConfig* model,
                     TrainConfig* train) {
  AsInvalidArgument(source, [&] {
    const YAML::Node root = ParseYaml(text, source);
    if (!root.IsNull()) LoadFields(root, source, "", Both(model, train));
  });
  ValidateBoth(source, model, train);
}

void LoadConfigFile(const std::string& path, ModelConfig* model, TrainConfig* train) {
  AsInvalidArgument(path, [&] {
    const YAML::Node root = ParseYamlFile(path);
    if (!root.IsNull()) LoadFields(root, path, "", Both(model, train));
  });
  ValidateBoth(path, model, train);
}

void ApplyKeyValues(const KeyValues& kv, const std::string& source, ModelConfig* model,
                    TrainConfig* train) {
  ModelConfig m;
  TrainConfig t;
  const nlohmann::json fields = FieldsToJson(Both(model ? &m : nullptr, train ? &t : nullptr));
  AsInvalidArgument(source, [&] {
    YAML::Node root(YAML::NodeType::Map);
    for (const auto& [key, value] : kv) {
      YAML::Node node(value);  // a scalar: the loader converts and range-checks it
      if (IsListKey(fields, key)) {
        node = YAML::Node(YAML::NodeType::Sequence);
        std::stringstream ss(value);
        for (std::string item; std::getline(ss, item, ',');) node.push_back(Trim(item));
      }
      SetYamlPath(root, key, node);
    }
    LoadFields(root, source, "", Both(model, train));
  });
  ValidateBoth(source, model, train);
}

void ApplyOverride(const std::string& key_equals_value, ModelConfig* model, TrainConfig* train) {
  const size_t eq = key_equals_value.find('=');
  if (eq == std::string::npos || Trim(key_equals_value.substr(0, eq)).empty())
    throw std::invalid_argument("command line: expected key=value, got '" + key_equals_value + "'");
  ApplyKeyValues({{Trim(key_equals_value.substr(0, eq)), Trim(key_equals_value.substr(eq + 1))}},
                 "command line '" + key_equals_value + "'", model, train);
}

ModelConfig ModelConfigFromKeyValues(const KeyValues& kv, const std::string& source) {
  KeyValues model_kv;
  for (const auto& expected : ToKeyValues(ModelConfig())) {
    const std::string& key = expected.first;
    const auto it =
        std::find_if(kv.rbegin(), kv.rend(), [&](const auto& p) { return p.first == key; });
    if (it != kv.rend())
      model_kv.push_back(*it);
    else if (key == "model.downsample")  // files written before the key pooled after every stage
      model_kv.emplace_back(key, "pool");
    else
      throw std::invalid_argument(source + ": missing config key '" + key + "'");
  }
  ModelConfig config;
  ApplyKeyValues(model_kv, source, &config, nullptr);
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
  ModelConfig m = model;
  TrainConfig t = train;
  return "# FFD configuration (docs/detector.md): YAML, model keys under model:.\n" +
         FieldsToYaml(Both(&m, &t));
}

std::string ConfigMarkdownRows() {
  ModelConfig m;
  TrainConfig t;
  return FieldsMarkdownRows(Both(&m, &t));
}

}  // namespace ffd::detector
