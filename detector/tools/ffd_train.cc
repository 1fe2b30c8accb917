// ffd_train: the LibTorch-only command line of the FFD core (runs on the bare GPU machine).
//   ffd_train train CONFIG [key=value ...]   train (resumes from out_dir), writes
//   out_dir/ffd.safetensors ffd_train summary [CONFIG] [key=value ...]  model summary: layers,
//   shapes, parameter count ffd_train bench [CONFIG] [key=value ...]    time per training
//   iteration, tiled vs global matching ffd_train make-discs OUT COUNT [CONFIG] [key=value ...]
//   synthetic packed dataset (smoke tests) ffd_train config                            print the
//   default configuration
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "detector/config.h"
#include "detector/dataset.h"
#include "detector/matcher.h"
#include "detector/model.h"
#include "detector/trainer.h"

namespace {

using namespace ffd::detector;

int Usage() {
  std::fprintf(stderr,
               "usage: ffd_train train CONFIG [key=value ...]\n"
               "       ffd_train summary [CONFIG] [key=value ...]\n"
               "       ffd_train bench [CONFIG] [key=value ...]\n"
               "       ffd_train make-discs OUT COUNT [CONFIG] [key=value ...]\n"
               "       ffd_train config\n");
  return 2;
}

void ApplyArgs(const std::vector<std::string>& args, ModelConfig* model, TrainConfig* train) {
  for (const std::string& a : args) {
    if (a.find('=') != std::string::npos) {
      ApplyOverride(a, model, train);
    } else {
      LoadConfigFile(a, model, train);
    }
  }
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

int Bench(ModelConfig model, TrainConfig train) {
  const int repeats = 6;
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
      "bench: torch %s, device %s, threads %d, input %dx%d, batch %d, %zu GT boxes, "
      "median of %d iterations after 2 warm-up\n",
      TORCH_VERSION, train.device.c_str(), torch::get_num_threads(), model.image_width,
      model.image_height, train.batch_size, gt, repeats);
  for (const std::string matcher : {"tiled", "global"}) {
    train.matcher = matcher;
    Trainer trainer(model, train);
    std::vector<double> step, match;
    for (int k = 0; k < repeats + 2; ++k) {
      const StepStats s = trainer.Step(batch);
      if (k >= 2) {
        step.push_back(s.step_ms);
        match.push_back(s.match_ms);
      }
    }
    std::printf("  %-6s matching: iteration %8.1f ms, matching %8.3f ms\n", matcher.c_str(),
                Median(step), Median(match));
  }
  return 0;
}

int Run(int argc, char** argv) {
  if (argc < 2) return Usage();
  const std::string cmd = argv[1];
  std::vector<std::string> args(argv + 2, argv + argc);
  ModelConfig model;
  TrainConfig train;
  if (cmd == "config") {
    std::printf("%s", FormatConfig(model, train).c_str());
    return 0;
  }
  if (cmd == "summary") {
    ApplyArgs(args, &model, &train);
    FfdModel m(model);
    std::printf("%s", ModelSummary(m).c_str());
    return 0;
  }
  if (cmd == "bench") {
    ApplyArgs(args, &model, &train);
    return Bench(model, train);
  }
  if (cmd == "make-discs") {
    if (args.size() < 2) return Usage();
    const std::string out = args[0];
    const int count = std::stoi(args[1]);
    ApplyArgs({args.begin() + 2, args.end()}, &model, &train);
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
  if (cmd == "train") {
    if (args.empty()) return Usage();
    ApplyArgs(args, &model, &train);
    if (train.train_data.empty()) throw std::invalid_argument("train: train_data is not set");
    const PackedDataset data = LoadPackedDataset(train.train_data);
    PackedDataset val;
    if (!train.val_data.empty()) val = LoadPackedDataset(train.val_data);
    Trainer trainer(model, train);
    FfdModel m = trainer.model();
    std::fprintf(stderr, "%s", ModelSummary(m).c_str());
    const double ap = trainer.Fit(data, train.val_data.empty() ? nullptr : &val);
    std::printf("done: %lld iterations, val AP50 %.4f, weights %s/ffd.safetensors\n",
                static_cast<long long>(trainer.iteration()), ap, train.out_dir.c_str());
    return 0;
  }
  return Usage();
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ffd_train: error: %s\n", e.what());
    return 1;
  }
}
