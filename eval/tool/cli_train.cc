// ffdtb train / synthesize / predict: FFD's training commands (detector/train_command.h), the same
// code `ffd_train` runs on a bare GPU machine, on the packed datasets `render-dataset --format
// packed` writes.
#include <cstdio>
#include <string>
#include <vector>

#include "detector/config.h"
#include "detector/train_command.h"
#include "eval/tool/cli.h"

namespace ffd::eval {

void AddTrainCommands(CLI::App& app) {
  const std::string config_help =
      "Config files and key=value overrides, applied in order (`ffdtb train --print-config` "
      "lists every key; docs/detector.md)";
  {
    auto args = std::make_shared<std::vector<std::string>>();
    auto print = std::make_shared<bool>(false);
    CLI::App* cmd = app.add_subcommand(
        "train", "Train FFD (resumes from out_dir; writes out_dir/ffd.safetensors)");
    cmd->add_option("config", *args, config_help);
    auto keys = std::make_shared<bool>(false);
    cmd->add_flag("--print-config", *print, "Print the default configuration (YAML) and exit");
    cmd->add_flag("--print-keys", *keys,
                  "Print every key's default, range and meaning as Markdown (docs/detector.md)");
    cmd->callback([args, print, keys] {
      if (*print) {
        std::printf("%s", detector::FormatConfig({}, {}).c_str());
        return;
      }
      if (*keys) {
        std::printf("%s", detector::ConfigMarkdownRows().c_str());
        return;
      }
      if (args->empty()) throw std::invalid_argument("train: give a CONFIG file or key=value");
      detector::RunTrainCommand(*args);
    });
  }
  {
    struct Args {
      std::string bases, sources, out;
      int count = 0;
      std::vector<std::string> config;
    };
    auto a = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand(
        "synthesize",
        "Occlusion-aware scene synthesis (paper): paste instances of SOURCES onto "
        "fruit-free BASES without overlaps, into a packed dataset");
    cmd->add_option("bases", a->bases, "Packed fruit-free images (base.safetensors)")->required();
    cmd->add_option("sources", a->sources, "Packed images with instance maps (data.safetensors)")
        ->required();
    cmd->add_option("out", a->out, "Output packed file")->required();
    cmd->add_option("count", a->count, "Number of scenes")->required()->check(CLI::PositiveNumber);
    cmd->add_option("config", a->config, "seed=, synthesis_max_instances= or a config file");
    cmd->callback(
        [a] { detector::RunSynthesizeCommand(a->bases, a->sources, a->out, a->count, a->config); });
  }
  {
    struct Args {
      std::string weights, data, out;
      std::vector<std::string> options;
    };
    auto a = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand(
        "predict", "Run FFD weights over a packed dataset and write a COCO results list");
    cmd->add_option("weights", a->weights, "FFD weights (.safetensors)")->required();
    cmd->add_option("data", a->data, "Packed dataset (data.safetensors)")->required();
    cmd->add_option("out", a->out, "COCO results JSON to write")->required();
    cmd->add_option("options", a->options,
                    "score_threshold=0.05 max_dets=100 batch=16 device=cpu threads=0");
    cmd->callback([a] { detector::RunPredictCommand(a->weights, a->data, a->out, a->options); });
  }
}

}  // namespace ffd::eval
