// FFD configuration: plain structs with their defaults, and one Visit per struct through the base's
// field visitor (common/config_fields.h) that is the single list of keys with their ranges: the
// YAML loader, the range checks, the weights file's key/value metadata and the docs table all
// come from it. No torch here; the visitor's YAML and JSON libraries are carried to the GPU
// machine.
//
// File format (docs/detector.md): YAML, training keys at the top and model keys under `model:`.
// On the command line and in a weights file's metadata the same keys are `key=value` pairs with
// model keys dotted (`model.tile_size=16`) and integer lists comma separated ("2,2,3,3,4").
// Unknown keys, malformed values and out-of-range values are errors naming the file, the line
// and the key.
#ifndef FFD_DETECTOR_CONFIG_H_
#define FFD_DETECTOR_CONFIG_H_

#include <string>
#include <utility>
#include <vector>

#include "detector/query_layout.h"

namespace ffd {
struct FieldVisitor;
}

namespace ffd::detector {

struct ModelConfig {
  int version = 1;
  int image_width = 320;                                     // px, network input
  int image_height = 256;                                    // px
  std::vector<int> backbone_layers{2, 2, 3, 3, 4};           // 3x3 conv+BN+ReLU per stage
  std::vector<int> backbone_channels{16, 32, 64, 128, 256};  // per stage
  int tile_size = 32;                 // px: 16, 32 or 64 (the stages' total stride)
  int queries_per_tile = 10;          // N_g
  int query_dim = 24;                 // d
  int lor_repeats = 3;                // QT + CCGC blocks
  int ccgc_expansion = 2;             // r
  std::string ccgc_gate = "sigmoid";  // sigmoid | softmax (ablation)
  int box_ffn_layers = 3;             // FFN_b depth (FFN_c has one layer)
  // Where each stage downsamples. "conv": its first 3x3 conv is strided, so every stage runs at
  // its output resolution (the paper's "each operating at a stride of 2"; 0.53 GMAC at 320x256).
  // "pool": VGG's max-pool after the stage's convs, which run at the input resolution (2.1 GMAC);
  // weights files written before this key existed are "pool".
  std::string downsample = "conv";

  // Per-stage total stride: 2 everywhere for 32 px tiles; the final stage's stride changes to 1
  // (16 px) or 4 (64 px), as in the paper's tile-size ablation.
  std::vector<int> StageStrides() const;
  // How stage s reaches its stride: the first conv's stride and the max-pool after the convs
  // (1: none); their product is StageStrides()[s].
  struct StageSampling {
    int conv_stride = 1;
    int pool = 1;
  };
  StageSampling Sampling(size_t stage) const;
  QueryLayout Layout() const;
  // Ranges and the rules between keys; throws std::invalid_argument naming the key and what is
  // valid.
  void Validate() const;

  // Every key (without the `model.` prefix) with its range: config.cc.
  void Visit(FieldVisitor& v);
};

struct TrainConfig {
  int version = 1;
  std::string train_data;            // packed dataset (docs/detector.md)
  std::string val_data;              // optional
  std::string out_dir = "runs/ffd";  // checkpoints, final weights, log
  int epochs = 1000;
  int max_iterations = 0;  // > 0: stop after this many iterations (overrides epochs)
  // > 0 (fresh runs, max_iterations = 0): after 30 iterations the run fixes its length to what
  // fits this many seconds at the rate measured so far, prints it and saves it as
  // train.max_iterations in the weights, so the run can be repeated with that max_iterations.
  int time_budget_s = 0;
  int batch_size = 8;
  double lr = 1e-3;
  double min_lr = 0.0;  // cosine annealing floor
  double weight_decay = 1e-4;
  double adam_beta1 = 0.9;
  double adam_beta2 = 0.99;
  int seed = 1;
  double background_weight = 0.1;    // CE weight of the background class (fruit has weight 1)
  double box_weight = 1.0;           // lambda in L = L_c + lambda * L_b, and in the matching cost
  double smooth_l1_beta = 1.0;       // beta of the smooth L1 loss
  std::string matcher = "tiled";     // tiled | global (DETR-style, for the timing comparison)
  bool mirror = true;                // horizontal flip with p = 0.5
  double augment_colour_p = 0.4;     // hue/saturation/brightness/contrast perturbation probability
  double augment_rotate_deg = 10;    // rotation in [-r, r] deg, boxes recomputed from masks
  double augment_translate_px = 50;  // translation in [-t, t] px
  double augment_scale = 0.2;        // scale in [1 - s, 1 + s]
  // Sensor augmentation (augment.h): each of blur, motion blur, exposure, noise, JPEG with this
  // probability; 0 turns it off (the recipe in assets/models/ffd_train.yaml sets it).
  double augment_sensor_p = 0.0;
  double augment_blur_px = 1.5;    // lens blur sigma up to this, px
  double augment_motion_px = 6.0;  // motion blur length up to this, px
  double augment_exposure_stops = 0.7;
  double augment_noise_dn = 8.0;  // noise sigma at mid-grey up to this, DN of 255
  int augment_jpeg_quality_min = 40;
  std::string synthesis_bases;  // packed fruit-free images: on-the-fly scene synthesis when set
  double synthesis_p = 0.5;     // probability a training sample is a synthesized scene
  int synthesis_max_instances = 100;  // N_max
  int val_every = 10;                 // epochs between validations (0: never)
  int checkpoint_every = 10;          // epochs between checkpoints (0: only at the end)
  bool progress = true;               // progress bar on stderr
  std::string device = "cpu";         // cpu | cuda | cuda:N
  int threads = 0;                    // torch intra-op threads; 0 keeps torch's default
  int data_threads = 0;  // threads preparing samples (synthesis, augmentation); 0: cores, at most 8

  void Validate() const;

  // Every key with its range: config.cc.
  void Visit(FieldVisitor& v);
};

using KeyValues = std::vector<std::pair<std::string, std::string>>;

// Every key of the config with its value as text, in visitor order.
KeyValues ToKeyValues(const ModelConfig& config);
KeyValues ToKeyValues(const TrainConfig& config);

// Parses YAML config text (`source` names it in errors) and applies it onto *model and *train
// (either may be null, then its keys are unknown). Validates the result.
void ApplyConfigText(const std::string& text, const std::string& source, ModelConfig* model,
                     TrainConfig* train);
// Reads a YAML config file and applies it (see ApplyConfigText).
void LoadConfigFile(const std::string& path, ModelConfig* model, TrainConfig* train);
// Applies key/value pairs (dotted model keys, lists comma separated) and validates the result.
void ApplyKeyValues(const KeyValues& kv, const std::string& source, ModelConfig* model,
                    TrainConfig* train);
// Applies one "key=value" override (command line).
void ApplyOverride(const std::string& key_equals_value, ModelConfig* model, TrainConfig* train);

// Builds a ModelConfig from stored key/values (a weights file's metadata); keys not starting with
// "model." are ignored, missing model keys are an error.
ModelConfig ModelConfigFromKeyValues(const KeyValues& kv, const std::string& source);
// The keys whose values differ, as "key: a vs b" lines; empty when equal.
std::vector<std::string> DiffConfigs(const ModelConfig& a, const ModelConfig& b);

// Config file text (YAML) for both structs.
std::string FormatConfig(const ModelConfig& model, const TrainConfig& train);
// Markdown rows "| `key` | default | range | unit | meaning |" of every key (docs/detector.md).
std::string ConfigMarkdownRows();

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_CONFIG_H_
