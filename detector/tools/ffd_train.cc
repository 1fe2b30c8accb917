// ffd_train: the LibTorch-only command line of the FFD core (runs on the bare GPU machine); train,
// synthesize and predict are the same code as `ffdtb train / synthesize / predict`
// (train_command.h).
//   ffd_train train CONFIG [key=value ...]        train (resumes from out_dir), writes
//                                                 out_dir/ffd.safetensors
//   ffd_train summary [CONFIG] [key=value ...]    model summary: layers, shapes, parameter count
//   ffd_train bench [CONFIG] [key=value ...]      time per training iteration, tiled vs global
//   ffd_train bench-data CONFIG [key=value ...] [samples=N]   data pipeline ms per sample
//   ffd_train bench-infer [CONFIG] [key=value ...] [weights=W] [batches=1,64] [iterations=N]
//                                                 inference forward time per batch size
//   ffd_train init-weights OUT [CONFIG] [key=value ...]   untrained weights (seed = `seed`)
//   ffd_train reference WEIGHTS OUT [batch=N]     one forward's inputs and outputs, for
//                                                 scripts/ffd_pytorch_eager.py to check against
//   ffd_train make-discs OUT COUNT [CONFIG] [key=value ...]   synthetic packed dataset
//   ffd_train synthesize BASES SOURCES OUT COUNT  occlusion-aware synthesis into a packed file
//   ffd_train predict WEIGHTS DATA OUT.json [...] COCO results list for a packed dataset
//   ffd_train config                              print the default configuration
#include <sys/resource.h>
#include <torch/torch.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "common/machine_info.h"
#include "common/quantile.h"
#include "detector/config.h"
#include "detector/dataset.h"
#include "detector/matcher.h"
#include "detector/model.h"
#include "detector/safetensors.h"
#include "detector/train_command.h"
#include "detector/trainer.h"

namespace {

using namespace ffd::detector;
using ffd::CurrentMachine;
using ffd::LoadAverageText;
using ffd::MachineInfo;
using ffd::Median;
using ffd::Quantile;

double CpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// The machine line (common/machine_info.h) with LibTorch's version, as every benchmark prints it.
std::string MachineLine() {
  const MachineInfo info = CurrentMachine({{"LibTorch", TORCH_VERSION}});
  return "host " + info.hostname + ", " + Describe(info) + ", load " + LoadAverageText();
}

// Matching alone on random predictions, for growing numbers of ground truth per image.
void BenchMatching(const ModelConfig& model, int batch_size) {
  const QueryLayout layout = model.Layout();
  torch::manual_seed(0);
  ModelOutput out{torch::randn({batch_size, layout.NumQueries(), 2}),
                  torch::randn({batch_size, layout.NumQueries(), 4}) * 0.5};
  std::printf("matching alone, batch %d, N_q %d, median of 5 (ms per batch):\n", batch_size,
              layout.NumQueries());
  for (int per_image : {10, 30, 100}) {
    DiscDatasetOptions o;
    o.count = batch_size;
    o.width = model.image_width;
    o.height = model.image_height;
    o.min_discs = o.max_discs = per_image;
    o.min_radius = 2.f;
    o.max_radius = 6.f;
    const PackedDataset data = MakeDiscDataset(o);
    std::vector<double> tiled, global;
    for (int k = 0; k < 5; ++k) {
      auto t0 = std::chrono::steady_clock::now();
      MatchTiled(out, data.boxes, layout, {});
      auto t1 = std::chrono::steady_clock::now();
      MatchGlobal(out, data.boxes, layout, {});
      auto t2 = std::chrono::steady_clock::now();
      tiled.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      global.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    }
    size_t gt = 0;
    for (const auto& b : data.boxes) gt += b.size();
    std::printf("  %3d GT/image (%zu placed): tiled %8.3f ms, global %9.3f ms (x%.0f)\n", per_image,
                gt, Median(tiled), Median(global), Median(global) / Median(tiled));
  }
}

int Bench(ModelConfig model, TrainConfig train) {
  const int repeats = 6;
  if (train.threads > 0) torch::set_num_threads(train.threads);
  DiscDatasetOptions discs;
  discs.count = train.batch_size;
  discs.width = model.image_width;
  discs.height = model.image_height;
  discs.min_discs = 20;
  discs.max_discs = 40;
  const PackedDataset data = MakeDiscDataset(discs);
  std::vector<int64_t> idx;
  for (int64_t i = 0; i < data.size(); ++i) idx.push_back(i);
  const Batch batch = MakeBatch(data, idx);
  size_t gt = 0;
  for (const auto& b : batch.boxes) gt += b.size();
  std::printf(
      "bench: %s, device %s, %d torch threads, input %dx%d, batch %d, %zu GT boxes, median of %d "
      "iterations after 2 warm-up\n",
      MachineLine().c_str(), train.device.c_str(), torch::get_num_threads(), model.image_width,
      model.image_height, train.batch_size, gt, repeats);
  for (const std::string matcher : {"tiled", "global"}) {
    train.matcher = matcher;
    Trainer trainer(model, train);
    std::vector<double> step, match, cpu;
    for (int k = 0; k < repeats + 2; ++k) {
      const double c0 = CpuSeconds();
      const StepStats s = trainer.Step(batch);
      if (k >= 2) {
        step.push_back(s.step_ms);
        match.push_back(s.match_ms);
        cpu.push_back(1e3 * (CpuSeconds() - c0));
      }
    }
    std::printf("  %-6s matching: iteration %8.1f ms wall, %8.1f ms CPU; matching %8.3f ms\n",
                matcher.c_str(), Median(step), Median(cpu), Median(match));
  }
  BenchMatching(model, train.batch_size);
  std::printf("load average after: %s\n", LoadAverageText().c_str());
  return 0;
}

// Takes `key=` out of args (the keys bench-infer and reference add to the config's); "" if absent.
std::string TakeArg(std::vector<std::string>* args, const std::string& key) {
  for (auto it = args->begin(); it != args->end(); ++it) {
    if (it->rfind(key + "=", 0) == 0) {
      const std::string value = it->substr(key.size() + 1);
      args->erase(it);
      return value;
    }
  }
  return "";
}

std::vector<int> ParseIntList(const std::string& text, const std::string& key) {
  std::vector<int> values;
  size_t pos = 0;
  while (pos <= text.size()) {
    const size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    char* end = nullptr;
    const long v = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || v < 1 || v > 65536) {
      throw std::invalid_argument(key + " = '" + text +
                                  "': expected comma-separated integers in [1, 65536]");
    }
    values.push_back(static_cast<int>(v));
    pos = comma + 1;
  }
  return values;
}

// Inference forward time per batch size: eval mode, no grad, the device synchronised after each
// forward by reading one output value back (works on every LibTorch version and device).
int BenchInfer(std::vector<std::string> args) {
  const std::string weights = TakeArg(&args, "weights");
  const std::string batches_text = TakeArg(&args, "batches");
  const std::string iterations_text = TakeArg(&args, "iterations");
  const std::vector<int> batches =
      ParseIntList(batches_text.empty() ? "1,64" : batches_text, "batches");
  const int iterations =
      ParseIntList(iterations_text.empty() ? "50" : iterations_text, "iterations")[0];
  ModelConfig model;
  TrainConfig train;
  ApplyConfigArgs(args, &model, &train);
  if (train.threads > 0) torch::set_num_threads(train.threads);
  torch::manual_seed(static_cast<uint64_t>(train.seed));
  FfdModel m = weights.empty() ? FfdModel(model) : LoadModel(weights);
  const ModelConfig& c = m->config();
  const torch::Device device(train.device);
  m->to(device);
  m->eval();
  torch::NoGradGuard no_grad;
  std::printf(
      "bench-infer: %s, device %s, %d torch threads, input %dx%d, weights %s, median of %d "
      "forwards after 5 warm-up\n",
      MachineLine().c_str(), train.device.c_str(), torch::get_num_threads(), c.image_width,
      c.image_height,
      weights.empty() ? ("untrained, seed " + std::to_string(train.seed)).c_str() : weights.c_str(),
      iterations);
  for (const int batch : batches) {
    const torch::Tensor images =
        PreprocessImages(
            torch::randint(0, 256, {batch, c.image_height, c.image_width, 3}, torch::kUInt8))
            .to(device);
    std::vector<double> ms;
    for (int k = 0; k < iterations + 5; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const ModelOutput out = m->forward(images);
      (void)out.boxes.select(0, 0)[0][0].item<float>();  // waits for the device
      const double dt =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (k >= 5) ms.push_back(dt);
    }
    std::printf("  batch %4d: median %9.3f ms, p90 %9.3f ms per forward, %10.1f frames/s\n", batch,
                Median(ms), Quantile(ms, 0.9), 1e3 * batch / Median(ms));
  }
  return 0;
}

// One eval-mode forward on seeded images, saved with its outputs (safetensors): images U8
// [B, H, W, 3], logits [B, Nq, 2], boxes [B, Nq, 4] (encoded), scores [B, Nq], decoded [B, Nq, 4].
int Reference(std::vector<std::string> args) {
  const std::string weights = args[0], out_path = args[1];  // Run checked there are two
  args.erase(args.begin(), args.begin() + 2);
  const std::string batch_text = TakeArg(&args, "batch");
  const int batch = ParseIntList(batch_text.empty() ? "2" : batch_text, "batch")[0];
  if (!args.empty())
    throw std::invalid_argument("reference: unexpected argument '" + args[0] + "'");
  FfdModel m = LoadModel(weights);
  m->eval();
  torch::NoGradGuard no_grad;
  const ModelConfig& c = m->config();
  torch::manual_seed(1234);
  const torch::Tensor images =
      torch::randint(0, 256, {batch, c.image_height, c.image_width, 3}, torch::kUInt8);
  const ModelOutput out = m->forward(PreprocessImages(images));
  TensorFile file;
  file.tensors = {{"images", images},
                  {"logits", out.logits.contiguous()},
                  {"boxes", out.boxes.contiguous()},
                  {"scores", torch::softmax(out.logits, 2).select(2, kFruitClass).contiguous()},
                  {"decoded", DecodeBoxes(out.boxes, c.Layout()).contiguous()}};
  file.metadata = {{"format", "ffd-reference"}, {"weights", weights}};
  WriteSafetensors(out_path, file);
  std::printf("wrote %s: %d images %dx%d and their outputs (N_q %d)\n", out_path.c_str(), batch,
              c.image_width, c.image_height, c.Layout().NumQueries());
  return 0;
}

// What each command takes; its positional words go to the command as they come.
struct Command {
  const char* name;
  const char* words;  // the positional words, as --help shows them
  const char* help;
  size_t min_words;
};
constexpr Command kCommands[] = {
    {"train", "CONFIG [key=value ...]",
     "train FFD from a config file (assets/models/ffd_train.yaml) and key=value overrides", 1},
    {"summary", "[CONFIG] [key=value ...]", "the model's layers and parameter counts", 0},
    {"bench", "[CONFIG] [key=value ...]", "time training steps on synthetic discs", 0},
    {"bench-data", "CONFIG [key=value ...] [samples=N]",
     "time the data pipeline (synthesis, augmentation) alone", 1},
    {"bench-infer", "[CONFIG] [key=value ...] [weights=W] [batches=1,64] [iterations=N]",
     "time eval-mode forwards per batch size", 0},
    {"init-weights", "OUT [CONFIG] [key=value ...]", "write untrained weights", 1},
    {"reference", "WEIGHTS OUT [batch=N]",
     "one forward on seeded images, saved with its outputs (for other runtimes to match)", 2},
    {"make-discs", "OUT COUNT [CONFIG] [key=value ...]", "a packed dataset of synthetic discs", 2},
    {"synthesize", "BASES SOURCES OUT COUNT [CONFIG] [key=value ...]",
     "occlusion-aware scene synthesis into a packed dataset", 4},
    {"predict",
     "WEIGHTS DATA OUT.json [score_threshold=0.05] [max_dets=100] [device=cuda] [batch=16]",
     "COCO detections of a packed dataset", 3},
    {"config", "", "print every config key with its default", 0},
};

int Dispatch(const std::string& cmd, std::vector<std::string> args) {
  ModelConfig model;
  TrainConfig train;
  if (cmd == "config") {
    std::printf("%s", FormatConfig(model, train).c_str());
    return 0;
  }
  if (cmd == "summary") {
    ApplyConfigArgs(args, &model, &train);
    FfdModel m(model);
    std::printf("%s", ModelSummary(m).c_str());
    return 0;
  }
  if (cmd == "bench") {
    ApplyConfigArgs(args, &model, &train);
    return Bench(model, train);
  }
  if (cmd == "bench-infer") return BenchInfer(args);
  if (cmd == "bench-data") {
    RunBenchDataCommand(args);
    return 0;
  }
  if (cmd == "reference") return Reference(args);
  if (cmd == "init-weights") {
    ApplyConfigArgs({args.begin() + 1, args.end()}, &model, &train);
    torch::manual_seed(static_cast<uint64_t>(train.seed));
    FfdModel m(model);
    SaveModel(args[0], m, {{"note", "untrained, torch seed " + std::to_string(train.seed)}});
    std::printf("wrote untrained weights (seed %d) to %s\n", train.seed, args[0].c_str());
    return 0;
  }
  if (cmd == "make-discs") {
    const std::string out = args[0];
    const int count = ParseIntList(args[1], "COUNT")[0];
    ApplyConfigArgs({args.begin() + 2, args.end()}, &model, &train);
    DiscDatasetOptions o;
    o.count = count;
    o.width = model.image_width;
    o.height = model.image_height;
    o.max_discs = 30;
    o.seed = static_cast<uint64_t>(train.seed);
    SavePackedDataset(out, MakeDiscDataset(o));
    std::printf("wrote %d images to %s\n", count, out.c_str());
    return 0;
  }
  if (cmd == "synthesize") {
    RunSynthesizeCommand(args[0], args[1], args[2], ParseIntList(args[3], "COUNT")[0],
                         {args.begin() + 4, args.end()});
    return 0;
  }
  if (cmd == "predict") {
    RunPredictCommand(args[0], args[1], args[2], {args.begin() + 3, args.end()});
    return 0;
  }
  RunTrainCommand(args);  // "train"
  return 0;
}

int Run(int argc, char** argv) {
  CLI::App app{
      "FFD in LibTorch: train, benchmark, predict (docs/detector.md). key=value words set "
      "ModelConfig and TrainConfig keys (ffd_train config lists them) after the CONFIG file's."};
  app.require_subcommand(1, 1);
  std::vector<std::string> words;
  for (const Command& c : kCommands) {
    CLI::App* sub = app.add_subcommand(c.name, c.help);
    if (*c.words) sub->add_option("words", words, c.words);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help is a success
  }
  const std::string cmd = app.get_subcommands().front()->get_name();
  for (const Command& c : kCommands) {
    if (cmd == c.name && words.size() < c.min_words) {
      std::fprintf(stderr, "ffd_train %s: needs %s\n", c.name, c.words);
      return 2;
    }
  }
  return Dispatch(cmd, words);
}

}  // namespace

int main(int argc, char** argv) {
  TuneAllocatorForTraining();
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ffd_train: error: %s\n", e.what());
    return 1;
  }
}
