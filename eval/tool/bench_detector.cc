// ffdtb bench detector: per-frame latency of FFD through OpenCV dnn (the BN-folded ONNX export)
// and LibTorch eager on the same weights in the same run, plus the colour baseline, on a seeded
// synthetic frame. Figures go to docs/benchmarks.md, "Detector".
#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <random>
#include <string>
#include <vector>

#include "common/machine_info.h"
#include "common/quantile.h"
#include "detector/ffd_detector.h"
#include "detector/onnx_export.h"
#include "detector/registry.h"
#include "eval/tool/cli.h"

namespace ffd::eval {
namespace {

struct DetectorBenchArgs {
  std::string weights;  // empty: untrained weights from `seed`
  std::uint64_t seed = 0;
  int width = 320, height = 256;
  int frames = 100, warmup = 10;
  int threads = 0;
  int profile_layers = 0;
  std::vector<std::string> detectors = {"ffd-dnn", "ffd-libtorch", "color"};
};

// Foliage-green noise with red discs of 8 to 30 px radius, seeded: a frame the colour baseline
// has work on, and that no detector can cache.
std::vector<uint8_t> SyntheticFrame(int width, int height, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> noise(-25, 25);
  std::vector<uint8_t> rgb(static_cast<size_t>(width) * height * 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      uint8_t* p = &rgb[(static_cast<size_t>(y) * width + x) * 3];
      p[0] = static_cast<uint8_t>(50 + noise(rng));
      p[1] = static_cast<uint8_t>(120 + noise(rng));
      p[2] = static_cast<uint8_t>(50 + noise(rng));
    }
  }
  std::uniform_real_distribution<float> ux(0, static_cast<float>(width)),
      uy(0, static_cast<float>(height)), ur(8, 30);
  for (int i = 0; i < 12; ++i) {
    const float cx = ux(rng), cy = uy(rng), r = ur(rng);
    for (int y = std::max(0, static_cast<int>(cy - r));
         y < std::min(height, static_cast<int>(cy + r) + 1); ++y) {
      for (int x = std::max(0, static_cast<int>(cx - r));
           x < std::min(width, static_cast<int>(cx + r) + 1); ++x) {
        if ((x + 0.5f - cx) * (x + 0.5f - cx) + (y + 0.5f - cy) * (y + 0.5f - cy) > r * r) continue;
        uint8_t* p = &rgb[(static_cast<size_t>(y) * width + x) * 3];
        p[0] = 200, p[1] = 35, p[2] = 40;
      }
    }
  }
  return rgb;
}

// CPU time of the whole process, ms: on a shared machine it shows the work a frame costs even when
// other users' jobs stretch the wall-clock time.
double ProcessCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

// The slowest layers of one dnn forward pass (cv::dnn::Net::getPerfProfile), to see where the
// time goes.
void ProfileDnn(const std::string& weights, const std::vector<uint8_t>& frame, int width,
                int height, int top, int frames) {
  const std::string bytes = detector::ExportFfdOnnx(weights);
  cv::dnn::Net net = cv::dnn::readNetFromONNX(bytes.data(), bytes.size());
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  const cv::Mat rgb(height, width, CV_8UC3, const_cast<uint8_t*>(frame.data()));
  net.setInput(cv::dnn::blobFromImage(rgb, 1.0, cv::Size(), cv::Scalar(), false, false, CV_32F));
  const std::vector<std::string> names = net.getLayerNames();
  std::vector<double> sum(names.size(), 0.0);
  for (int f = 0; f < frames; ++f) {
    std::vector<cv::Mat> out;
    net.forward(out, std::vector<std::string>{"scores", "boxes"});
    std::vector<double> t;
    net.getPerfProfile(t);
    for (size_t i = 0; i < t.size() && i < sum.size(); ++i) sum[i] += t[i];
  }
  const double ms_per_tick = 1e3 / cv::getTickFrequency() / frames;
  std::vector<size_t> order(names.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return sum[a] > sum[b]; });
  double total = 0;
  for (double s : sum) total += s;
  std::printf("dnn layer profile (mean of %d forwards, total %.2f ms; %zu layers after fusion):\n",
              frames, total * ms_per_tick, names.size());
  for (int i = 0; i < top && i < static_cast<int>(order.size()); ++i) {
    const size_t k = order[i];
    std::printf("  %7.3f ms  %s (%s)\n", sum[k] * ms_per_tick, names[k].c_str(),
                net.getLayer(static_cast<int>(k) + 1)->type.c_str());
  }
}

void RunDetectorBench(const DetectorBenchArgs& args) {
  if (args.threads > 0) cv::setNumThreads(args.threads);
  std::string weights = args.weights;
  std::string weights_note;
  if (weights.empty()) {
    weights = (std::filesystem::temp_directory_path() /
               ("ffdtb_bench_detector_" + std::to_string(::getpid()) + ".safetensors"))
                  .string();
    detector::ModelConfig config;
    config.image_width = args.width;
    config.image_height = args.height;
    detector::WriteUntrainedFfdWeights(weights, args.seed, config);
    weights_note = "untrained default-initialised FFD (torch seed " + std::to_string(args.seed) +
                   "; no --weights given)";
  } else {
    weights_note = args.weights;
  }
  const std::vector<uint8_t> frame = SyntheticFrame(args.width, args.height, args.seed);
  const detector::Image image{frame.data(), args.width, args.height};

  std::printf("machine  %s\nload     %s (1, 5, 15 min)\n", Describe(ToolMachine()).c_str(),
              LoadAverageText().c_str());
  std::printf("frame    %dx%d seeded synthetic (seed %llu), %d timed frames after %d warm-up\n",
              args.width, args.height, static_cast<unsigned long long>(args.seed), args.frames,
              args.warmup);
  std::printf("weights  %s\nthreads  OpenCV %d%s\n", weights_note.c_str(), cv::getNumThreads(),
              args.threads > 0 ? " (--threads; also torch)" : " (default), torch default");

  for (const std::string& which : args.detectors) {
    detector::DetectorSpec spec;
    spec.score_threshold = 0.5f;
    const std::string threads = args.threads > 0 ? ";threads=" + std::to_string(args.threads) : "";
    if (which == "ffd-dnn" || which == "ffd-libtorch") {
      spec.name = "ffd";
      spec.weights = weights;
      spec.config = (which == "ffd-dnn" ? "backend=dnn" : "backend=libtorch") + threads;
    } else {
      spec.name = which;
    }
    std::unique_ptr<detector::Detector> det = detector::MakeDetector(spec);
    std::vector<double> ms, cpu_ms;
    size_t boxes = 0;
    for (int i = 0; i < args.warmup + args.frames; ++i) {
      const double c0 = ProcessCpuMs();
      boxes = det->Detect(image).size();
      if (i >= args.warmup) {
        ms.push_back(det->last_latency_ms());
        cpu_ms.push_back(ProcessCpuMs() - c0);
      }
    }
    std::printf(
        "%-13s median %7.2f ms  p90 %7.2f ms  min %7.2f ms  (%5.1f frames/s), CPU %7.2f ms/frame "
        "(%zu boxes at score >= %.2f)\n",
        which.c_str(), Quantile(ms, 0.5), Quantile(ms, 0.9), Quantile(ms, 0.0),
        1e3 / Quantile(ms, 0.5), Quantile(cpu_ms, 0.5), boxes, spec.score_threshold);
  }
  std::printf("load     %s after\n", LoadAverageText().c_str());
  if (args.profile_layers > 0) {
    ProfileDnn(weights, frame, args.width, args.height, args.profile_layers,
               std::max(1, args.frames / 2));
  }
  if (args.weights.empty()) std::filesystem::remove(weights);
}

}  // namespace

void AddDetectorBench(CLI::App& bench) {
  auto args = std::make_shared<DetectorBenchArgs>();
  CLI::App* cmd = bench.add_subcommand(
      "detector", "Per-frame latency: FFD via OpenCV dnn and LibTorch eager, colour baseline");
  cmd->add_option("--weights", args->weights,
                  "FFD weights (*.safetensors); default: untrained weights from --seed");
  cmd->add_option("--seed", args->seed, "Seed of the untrained weights and the frame")
      ->capture_default_str();
  AddImageSizeOptions(cmd, &args->width, &args->height);
  cmd->add_option("--frames", args->frames, "Timed frames per detector")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--warmup", args->warmup, "Untimed frames first")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--threads", args->threads, "OpenCV and torch threads (0: their defaults)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--detectors", args->detectors, "Any of ffd-dnn, ffd-libtorch, color")
      ->capture_default_str();
  cmd->add_option("--profile", args->profile_layers,
                  "Also print the N slowest layers of the dnn forward pass")
      ->capture_default_str();
  cmd->callback([args] { RunDetectorBench(*args); });
}

}  // namespace ffd::eval
