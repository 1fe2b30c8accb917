#include "detector/train_command.h"

#include <malloc.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "common/file_io.h"
#include "common/parallel_for.h"
#include "detector/config.h"
#include "detector/dataset.h"
#include "detector/model.h"
#include "detector/safetensors.h"
#include "detector/synthesis.h"
#include "detector/trainer.h"

namespace ffd::detector {

void TuneAllocatorForTraining() {
#ifdef __GLIBC__
  // Keep freed activations in the heap instead of returning them to the kernel each iteration:
  // on the 2-core CI machine this cut a 320x256 batch-8 CPU step from ~4 s to ~1.1 s of CPU time
  // (system time from page faults fell tenfold). The environment (MALLOC_*_) still overrides.
  if (std::getenv("MALLOC_MMAP_THRESHOLD_") == nullptr) {
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    mallopt(M_TOP_PAD, 512 << 20);
  }
#endif
}

void ApplyConfigArgs(const std::vector<std::string>& args, ModelConfig* model, TrainConfig* train) {
  for (const std::string& a : args) {
    if (a.find('=') != std::string::npos) {
      ApplyOverride(a, model, train);
    } else {
      LoadConfigFile(a, model, train);
    }
  }
}

namespace {

std::vector<std::string> SplitList(const std::string& list) {
  std::vector<std::string> items;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) items.push_back(item);
  return items;
}

// One or more packed files (comma separated) as one dataset.
PackedDataset LoadPackedList(const std::string& list) {
  std::vector<PackedDataset> parts;
  for (const std::string& path : SplitList(list)) parts.push_back(LoadPackedDataset(path));
  if (parts.empty()) throw std::invalid_argument("dataset: empty file list '" + list + "'");
  if (parts.size() == 1) return parts[0];
  PackedDataset all;
  std::vector<torch::Tensor> images, maps;
  bool with_maps = true;
  for (const PackedDataset& p : parts) {
    if (p.Width() != parts[0].Width() || p.Height() != parts[0].Height()) {
      throw std::invalid_argument("dataset: '" + list + "' mixes image sizes " +
                                  std::to_string(parts[0].Width()) + "x" +
                                  std::to_string(parts[0].Height()) + " and " +
                                  std::to_string(p.Width()) + "x" + std::to_string(p.Height()));
    }
    images.push_back(p.images);
    with_maps = with_maps && p.instance_map.defined();
    if (p.instance_map.defined()) maps.push_back(p.instance_map);
    all.boxes.insert(all.boxes.end(), p.boxes.begin(), p.boxes.end());
    all.instance_ids.insert(all.instance_ids.end(), p.instance_ids.begin(), p.instance_ids.end());
  }
  all.images = torch::cat(images);
  if (with_maps) all.instance_map = torch::cat(maps);
  all.Validate();
  return all;
}

}  // namespace

void RunTrainCommand(const std::vector<std::string>& args) {
  TuneAllocatorForTraining();
  ModelConfig model;
  TrainConfig train;
  ApplyConfigArgs(args, &model, &train);
  if (train.train_data.empty()) throw std::invalid_argument("train: train_data is not set");
  const PackedDataset data = LoadPackedList(train.train_data);
  PackedDataset val, bases;
  if (!train.val_data.empty()) val = LoadPackedList(train.val_data);
  if (!train.synthesis_bases.empty()) bases = LoadPackedList(train.synthesis_bases);
  std::fprintf(
      stderr, "train: %lld training images%s%s\n", static_cast<long long>(data.size()),
      val.size() ? (", " + std::to_string(val.size()) + " validation").c_str() : "",
      bases.size() ? (", " + std::to_string(bases.size()) + " synthesis bases").c_str() : "");
  {
    FfdModel cpu_copy(model);  // the summary runs a CPU forward pass; the trainer may be on a GPU
    std::fprintf(stderr, "%s", ModelSummary(cpu_copy).c_str());
  }
  Trainer trainer(model, train);
  const double ap = trainer.Fit(data, train.val_data.empty() ? nullptr : &val,
                                train.synthesis_bases.empty() ? nullptr : &bases);
  std::printf("done: %lld iterations, val AP50 %.4f, weights %s/ffd.safetensors\n",
              static_cast<long long>(trainer.iteration()), ap, train.out_dir.c_str());
}

void RunBenchDataCommand(const std::vector<std::string>& args) {
  TuneAllocatorForTraining();
  int samples = 200;
  std::vector<std::string> config_args;
  for (const std::string& a : args) {
    if (a.rfind("samples=", 0) == 0) {
      samples = std::stoi(a.substr(8));
      if (samples < 1) throw std::invalid_argument("bench-data: samples must be >= 1, got " + a);
    } else {
      config_args.push_back(a);
    }
  }
  ModelConfig model;
  TrainConfig train;
  ApplyConfigArgs(config_args, &model, &train);
  if (train.train_data.empty()) throw std::invalid_argument("bench-data: train_data is not set");
  const PackedDataset data = LoadPackedList(train.train_data);
  PackedDataset bases;
  if (!train.synthesis_bases.empty()) bases = LoadPackedList(train.synthesis_bases);
  if (train.threads > 0) torch::set_num_threads(train.threads);
  const int threads = DataThreads(train);
  using Clock = std::chrono::steady_clock;
  auto ms_per_sample = [&](double synthesis_p, int thread_count) {
    TrainConfig t = train;
    t.synthesis_p = synthesis_p;
    const PackedDataset* b = bases.size() > 0 ? &bases : nullptr;
    const auto start = Clock::now();
    ParallelFor(static_cast<size_t>(samples), thread_count, [&](size_t k) {
      PrepareTrainingSample(t, data, b, static_cast<int64_t>(k) % data.size(), 0, k);
    });
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count() / samples;
  };
  std::printf(
      "bench-data: %lld images %dx%d, %lld synthesis bases, %d samples, %u CPUs, torch "
      "threads %d\n",
      static_cast<long long>(data.size()), data.Width(), data.Height(),
      static_cast<long long>(bases.size()), samples, std::thread::hardware_concurrency(),
      torch::get_num_threads());
  std::printf("  1 thread, dataset image + augmentation: %7.2f ms/sample\n", ms_per_sample(0, 1));
  if (bases.size() > 0) {
    std::printf("  1 thread, synthesized + augmentation:   %7.2f ms/sample\n", ms_per_sample(1, 1));
  }
  const double p = bases.size() > 0 ? train.synthesis_p : 0.0;
  const double ms = ms_per_sample(p, threads);
  std::printf("  %d threads, synthesis_p %.2f:            %7.2f ms/sample = %.0f samples/s\n",
              threads, p, ms, 1000.0 / ms);
}

void RunSynthesizeCommand(const std::string& bases, const std::string& sources,
                          const std::string& out, int count, const std::vector<std::string>& args) {
  ModelConfig model;
  TrainConfig train;
  ApplyConfigArgs(args, &model, &train);
  if (count <= 0) throw std::invalid_argument("synthesize: COUNT must be positive");
  SynthesisOptions options;
  options.max_instances = train.synthesis_max_instances;
  const PackedDataset scenes = SynthesizeDataset(LoadPackedList(bases), LoadPackedList(sources),
                                                 count, options, static_cast<uint64_t>(train.seed));
  SavePackedDataset(out, scenes);
  std::printf("wrote %d synthesized scenes to %s\n", count, out.c_str());
}

void RunPredictCommand(const std::string& weights, const std::string& data_path,
                       const std::string& out_json, const std::vector<std::string>& args) {
  ModelConfig model_config;
  TrainConfig train;
  float score_threshold = 0.05f;
  int max_dets = 100, batch = 16;
  std::vector<std::string> config_args;
  for (const std::string& a : args) {
    const auto eq = a.find('=');
    const std::string key = a.substr(0, eq),
                      value = eq == std::string::npos ? "" : a.substr(eq + 1);
    try {
      if (key == "score_threshold") {
        score_threshold = std::stof(value);
      } else if (key == "max_dets") {
        max_dets = std::stoi(value);
      } else if (key == "batch") {
        batch = std::stoi(value);
      } else {
        config_args.push_back(a);
        continue;
      }
    } catch (const std::logic_error&) {
      throw std::invalid_argument("predict: " + key + " = '" + value + "' is not a number");
    }
  }
  if (score_threshold < 0 || score_threshold > 1 || max_dets < 1 || batch < 1)
    throw std::invalid_argument(
        "predict: need 0 <= score_threshold <= 1, max_dets >= 1, batch >= 1");
  ApplyConfigArgs(config_args, nullptr, &train);
  if (train.threads > 0) torch::set_num_threads(train.threads);
  const torch::Device device(train.device);
  FfdModel model = LoadModel(weights);
  model->to(device);
  model->eval();
  const QueryLayout layout = model->config().Layout();
  const PackedDataset data = LoadPackedList(data_path);
  if (data.Width() != layout.image_width || data.Height() != layout.image_height) {
    throw std::invalid_argument("predict: '" + data_path + "' holds " +
                                std::to_string(data.Width()) + "x" + std::to_string(data.Height()) +
                                " images, the model takes " + std::to_string(layout.image_width) +
                                "x" + std::to_string(layout.image_height));
  }
  torch::NoGradGuard no_grad;
  std::ostringstream json;
  json << "[";
  bool first = true;
  char buf[160];
  for (int64_t start = 0; start < data.size(); start += batch) {
    const int64_t end = std::min<int64_t>(data.size(), start + batch);
    const torch::Tensor input = PreprocessImages(data.images.slice(0, start, end).to(device));
    ModelOutput out = model->forward(input);
    out.logits = out.logits.cpu();
    out.boxes = out.boxes.cpu();
    std::vector<std::vector<Detection>> dets = DecodeDetections(out, layout, score_threshold);
    for (size_t k = 0; k < dets.size(); ++k) {
      std::vector<Detection>& d = dets[k];
      std::sort(d.begin(), d.end(),
                [](const Detection& a, const Detection& b) { return a.score > b.score; });
      if (static_cast<int>(d.size()) > max_dets) d.resize(max_dets);
      for (const Detection& x : d) {
        const float x0 =
            std::clamp(static_cast<float>(x.box.x0), 0.f, static_cast<float>(layout.image_width));
        const float y0 =
            std::clamp(static_cast<float>(x.box.y0), 0.f, static_cast<float>(layout.image_height));
        const float x1 =
            std::clamp(static_cast<float>(x.box.x1), 0.f, static_cast<float>(layout.image_width));
        const float y1 =
            std::clamp(static_cast<float>(x.box.y1), 0.f, static_cast<float>(layout.image_height));
        std::snprintf(buf, sizeof(buf),
                      "%s\n{\"image_id\": %lld, \"category_id\": 1, \"bbox\": [%.3f, %.3f, %.3f, "
                      "%.3f], \"score\": %.6f}",
                      first ? "" : ",", static_cast<long long>(start + k + 1), x0, y0, x1 - x0,
                      y1 - y0, x.score);
        json << buf;
        first = false;
      }
    }
  }
  json << "\n]\n";
  WriteFileAtomic(out_json, json.str());
  std::printf("wrote detections of %lld images to %s\n", static_cast<long long>(data.size()),
              out_json.c_str());
}

}  // namespace ffd::detector
