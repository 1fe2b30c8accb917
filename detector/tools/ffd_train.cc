// ffd_train: the LibTorch-only command line of the FFD core (runs on the bare GPU machine); train,
// synthesize and predict are the same code as `ffdtb train / synthesize` (train_command.h).
//   train CONFIG [key=value ...]          train (resumes from out_dir), writes
//   out_dir/ffd.safetensors summary [CONFIG] [key=value ...]      model summary: layers, shapes,
//   parameter count bench [CONFIG] [key=value ...]        time per training iteration, tiled vs
//   global matching make-discs OUT COUNT [CONFIG] [...]   synthetic packed dataset (smoke tests)
//   synthesize BASES SOURCES OUT COUNT    occlusion-aware synthesis into a packed file
//   predict WEIGHTS DATA OUT.json [...]   COCO results list for a packed dataset
//   config                                print the default configuration
#include <sys/resource.h>
#include <torch/torch.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "detector/config.h"
#include "detector/dataset.h"
#include "detector/matcher.h"
#include "detector/model.h"
#include "detector/train_command.h"
#include "detector/trainer.h"

namespace {

using namespace ffd::detector;

int Usage() {
  std::fprintf(
      stderr,
      "usage: ffd_train train CONFIG [key=value ...]\n"
      "       ffd_train summary [CONFIG] [key=value ...]\n"
      "       ffd_train bench [CONFIG] [key=value ...]\n"
      "       ffd_train make-discs OUT COUNT [CONFIG] [key=value ...]\n"
      "       ffd_train synthesize BASES SOURCES OUT COUNT [CONFIG] [key=value ...]\n"
      "       ffd_train predict WEIGHTS DATA OUT.json [score_threshold=0.05] [max_dets=100]"
      " [device=cuda] [batch=16]\n"
      "       ffd_train config\n");
  return 2;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

double CpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double LoadAverage() {
  double load[1] = {0.0};
  return getloadavg(load, 1) == 1 ? load[0] : -1.0;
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
  char host[256] = "?";
  gethostname(host, sizeof(host) - 1);
  std::printf(
      "bench: host %s, %ld online CPUs, load average %.2f, torch %s, device %s, "
      "%d torch threads, input %dx%d, batch %d, %zu GT boxes, median of %d iterations "
      "after 2 warm-up\n",
      host, sysconf(_SC_NPROCESSORS_ONLN), LoadAverage(), TORCH_VERSION, train.device.c_str(),
      torch::get_num_threads(), model.image_width, model.image_height, train.batch_size, gt,
      repeats);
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
  std::printf("load average after: %.2f\n", LoadAverage());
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
    ApplyConfigArgs(args, &model, &train);
    FfdModel m(model);
    std::printf("%s", ModelSummary(m).c_str());
    return 0;
  }
  if (cmd == "bench") {
    ApplyConfigArgs(args, &model, &train);
    return Bench(model, train);
  }
  if (cmd == "make-discs") {
    if (args.size() < 2) return Usage();
    const std::string out = args[0];
    const int count = std::stoi(args[1]);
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
    if (args.size() < 4) return Usage();
    RunSynthesizeCommand(args[0], args[1], args[2], std::stoi(args[3]),
                         {args.begin() + 4, args.end()});
    return 0;
  }
  if (cmd == "predict") {
    if (args.size() < 3) return Usage();
    RunPredictCommand(args[0], args[1], args[2], {args.begin() + 3, args.end()});
    return 0;
  }
  if (cmd == "train") {
    if (args.empty()) return Usage();
    RunTrainCommand(args);
    return 0;
  }
  return Usage();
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
