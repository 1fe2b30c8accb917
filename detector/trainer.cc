#include "detector/trainer.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <random>
#include <set>
#include <thread>

#include "common/file_io.h"
#include "common/parallel_for.h"
#include "detector/augment.h"
#include "detector/safetensors.h"
#include "detector/synthesis.h"
#include "eval/metrics/coco_evaluator.h"
#include "eval/metrics/coco_summary.h"

namespace ffd::detector {
namespace {

constexpr uint64_t kShuffleStream = 2;
constexpr uint64_t kAugmentStream = 3;
constexpr uint64_t kSynthesisStream = 5;

constexpr double kPi = 3.14159265358979323846;

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Epoch's sample order: Fisher-Yates with our own generator (portable, reproducible on resume).
std::vector<int64_t> EpochOrder(int64_t n, uint64_t seed, int64_t epoch) {
  std::vector<int64_t> order(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) order[i] = i;
  std::mt19937_64 rng(DeriveSeed(seed, kShuffleStream, static_cast<uint64_t>(epoch)));
  for (int64_t i = n - 1; i > 0; --i) std::swap(order[i], order[rng() % (i + 1)]);
  return order;
}

std::string Hms(double seconds) {
  const long s = static_cast<long>(std::max(0.0, seconds));
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

}  // namespace

Trainer::Trainer(const ModelConfig& model, const TrainConfig& train)
    : model_config_(model), train_(train), device_(train.device) {
  model_config_.Validate();
  train_.Validate();
  if (train_.threads > 0) torch::set_num_threads(train_.threads);
  torch::manual_seed(static_cast<uint64_t>(train_.seed));
  model_ = FfdModel(model_config_);
  model_->to(device_);
  optimizer_ = std::make_unique<torch::optim::Adam>(
      model_->parameters(), torch::optim::AdamOptions(train_.lr)
                                .betas(std::make_tuple(train_.adam_beta1, train_.adam_beta2))
                                .weight_decay(train_.weight_decay));
}

double Trainer::LrAt(int64_t iteration, int64_t total) const {
  if (total <= 1) return train_.lr;
  const double t = static_cast<double>(std::min(iteration, total)) / static_cast<double>(total);
  return train_.min_lr + 0.5 * (train_.lr - train_.min_lr) * (1.0 + std::cos(kPi * t));
}

void Trainer::SetLr(double lr) {
  for (auto& group : optimizer_->param_groups()) {
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
  }
}

int64_t Trainer::IterationsPerEpoch(int64_t dataset_size) const {
  // Full batches only (constant batch statistics); a dataset smaller than a batch is one batch.
  return std::max<int64_t>(1, dataset_size / train_.batch_size);
}

int64_t Trainer::TotalIterations(int64_t dataset_size) const {
  if (train_.max_iterations > 0) return train_.max_iterations;
  return IterationsPerEpoch(dataset_size) * train_.epochs;
}

StepStats Trainer::Step(const Batch& batch) {
  const auto t0 = Clock::now();
  const QueryLayout layout = model_config_.Layout();
  model_->train();
  const ModelOutput out = model_->forward(PreprocessImages(batch.images.to(device_)));
  const MatchCostConfig cost{train_.box_weight, train_.smooth_l1_beta};
  const auto tm = Clock::now();
  const std::vector<ImageMatch> matches = train_.matcher == "global"
                                              ? MatchGlobal(out, batch.boxes, layout, cost)
                                              : MatchTiled(out, batch.boxes, layout, cost);
  StepStats stats;
  stats.match_ms = MsSince(tm);
  const LossConfig loss_config{train_.background_weight, train_.box_weight, train_.smooth_l1_beta};
  const LossTerms loss = ComputeLoss(out, matches, batch.boxes, layout, loss_config);
  optimizer_->zero_grad();
  loss.total.backward();
  optimizer_->step();
  stats.loss = loss.total.item<double>();
  stats.classification = loss.classification.item<double>();
  stats.box = loss.box.item<double>();
  stats.matched = loss.matched;
  stats.unmatched_gt = loss.unmatched_gt;
  stats.lr = static_cast<torch::optim::AdamOptions&>(optimizer_->param_groups()[0].options()).lr();
  stats.step_ms = MsSince(t0);
  return stats;
}

double Trainer::EvaluateAp50(const PackedDataset& data, int batch_size) {
  TORCH_CHECK(
      data.Width() == model_config_.image_width && data.Height() == model_config_.image_height,
      "EvaluateAp50: dataset images are ", data.Width(), "x", data.Height(), ", the model expects ",
      model_config_.image_width, "x", model_config_.image_height);
  torch::NoGradGuard no_grad;
  model_->eval();
  // COCO's evaluator, as `ffdtb eval-detections` and the results tables use it: the AP50 logged
  // here is the one they print for the same images.
  eval::Evaluator evaluator;
  for (int64_t start = 0; start < data.size(); start += batch_size) {
    std::vector<int64_t> idx;
    for (int64_t i = start; i < std::min<int64_t>(data.size(), start + batch_size); ++i)
      idx.push_back(i);
    const Batch batch = MakeBatch(data, idx);
    const ModelOutput out = model_->forward(PreprocessImages(batch.images.to(device_)));
    const std::vector<std::vector<Detection>> decoded =
        DecodeDetections(out, model_config_.Layout(), 0.01f);
    for (size_t k = 0; k < idx.size(); ++k) {
      std::vector<eval::GroundTruthBox> gt;
      for (const BoxF& b : batch.boxes[k]) {
        eval::GroundTruthBox g;
        g.id = static_cast<int64_t>(gt.size());
        g.image_id = idx[k];
        g.bbox = b.Cast<double>();
        gt.push_back(g);
      }
      std::vector<eval::Detection> dt;
      for (const Detection& d : decoded[k]) {
        eval::Detection e;
        e.image_id = idx[k];
        e.bbox = d.box;
        e.score = d.score;
        dt.push_back(e);
      }
      evaluator.AddFrame(idx[k], gt, dt);
    }
  }
  model_->train();
  const eval::EvalResult result = evaluator.Evaluate();
  return eval::SummarizeAverage(result, /*precision=*/true, 0.5, "all",
                                result.params.max_dets.back());
}

void Trainer::SaveCheckpoint() const {
  namespace fs = std::filesystem;
  fs::create_directories(train_.out_dir);
  // The optimiser state first, under its iteration's name; then the weights, renamed into place
  // last (WriteSafetensors), name it: a kill at any moment leaves a matching pair.
  const std::string optim_name = "checkpoint_optim_" + std::to_string(iteration_) + ".pt";
  {
    AtomicFile file(train_.out_dir + "/" + optim_name);
    torch::save(*optimizer_, file.stream());
    file.Commit();
  }
  FfdModel model = model_;
  KeyValues extra{{"iteration", std::to_string(iteration_)}, {"optimizer_state", optim_name}};
  for (const auto& [k, v] : ToKeyValues(train_)) extra.emplace_back("train." + k, v);
  SaveModel(train_.out_dir + "/checkpoint.safetensors", model, extra);
  std::error_code error;  // older states: no longer named by the checkpoint
  for (const auto& entry : fs::directory_iterator(train_.out_dir, error)) {
    const std::string name = entry.path().filename().string();
    if (name != optim_name && name.rfind("checkpoint_optim", 0) == 0)
      fs::remove(entry.path(), error);
  }
}

bool Trainer::TryResume() {
  const std::string weights = train_.out_dir + "/checkpoint.safetensors";
  if (!std::filesystem::exists(weights)) return false;
  const TensorFile file = ReadSafetensors(weights);
  // A checkpoint continues only the run that wrote it: the keys that shape the trajectory must
  // match (the run's length, where it writes and how it reports may change).
  static const std::set<std::string> kMayChange = {
      "out_dir",          "epochs",   "max_iterations", "time_budget_s", "val_every",
      "checkpoint_every", "progress", "device",         "threads",       "data_threads"};
  std::string changed;
  for (const auto& [key, value] : ToKeyValues(train_)) {
    const std::string* stored = file.FindMetadata("train." + key);
    if (kMayChange.count(key) || stored == nullptr || *stored == value) continue;
    changed += (changed.empty() ? "" : ", ") + key + " = " + *stored + " (now " + value + ")";
  }
  if (!changed.empty())
    throw std::runtime_error("checkpoint '" + weights + "' was trained with " + changed +
                             "; resume with the same training config or use a new out_dir");
  const std::string* state = file.FindMetadata("optimizer_state");
  const std::string optim = train_.out_dir + "/" + (state ? *state : "checkpoint_optim.pt");
  if (!std::filesystem::exists(optim))
    throw std::runtime_error("checkpoint '" + weights + "' names optimiser state '" + optim +
                             "', which is missing");
  LoadWeights(weights, model_);  // checks config and shapes
  const std::string* it = file.FindMetadata("iteration");
  if (it == nullptr) throw std::runtime_error("checkpoint '" + weights + "' lacks 'iteration'");
  torch::load(*optimizer_, optim);
  iteration_ = std::stoll(*it);
  return true;
}

Sample PrepareTrainingSample(const TrainConfig& train, const PackedDataset& data,
                             const PackedDataset* synthesis_bases, int64_t index, int64_t iteration,
                             size_t slot) {
  SynthesisOptions synthesis;
  synthesis.max_instances = train.synthesis_max_instances;
  AugmentOptions augment;
  augment.mirror = train.mirror;
  augment.colour_p = train.augment_colour_p;
  augment.rotate_deg = train.augment_rotate_deg;
  augment.translate_px = train.augment_translate_px;
  augment.scale = train.augment_scale;
  augment.sensor_p = train.augment_sensor_p;
  augment.blur_px = train.augment_blur_px;
  augment.motion_px = train.augment_motion_px;
  augment.exposure_stops = train.augment_exposure_stops;
  augment.noise_dn = train.augment_noise_dn;
  augment.jpeg_quality_min = train.augment_jpeg_quality_min;
  // Every sample draws from its own streams, derived from the iteration and its slot in the batch.
  const uint64_t it = static_cast<uint64_t>(iteration);
  std::mt19937_64 synth_rng(DeriveSeed(DeriveSeed(train.seed, kSynthesisStream, it), slot, 0));
  std::mt19937_64 augment_rng(DeriveSeed(DeriveSeed(train.seed, kAugmentStream, it), slot, 0));
  Sample sample{data.images[index],
                data.instance_map.defined() ? data.instance_map[index] : torch::Tensor(),
                data.boxes[index], data.instance_ids[index]};
  if (synthesis_bases != nullptr && train.synthesis_p > 0 &&
      static_cast<double>(synth_rng() >> 11) * 0x1.0p-53 < train.synthesis_p) {
    const int64_t base = static_cast<int64_t>(synth_rng() % synthesis_bases->size());
    SynthesizedScene scene =
        SynthesizeScene(synthesis_bases->images[base], data, synthesis, synth_rng);
    sample = {scene.image, scene.instance_map, std::move(scene.boxes),
              std::move(scene.instance_ids)};
  }
  return Augment(sample, augment, augment_rng);
}

int DataThreads(const TrainConfig& train) {
  if (train.data_threads > 0) return train.data_threads;
  return static_cast<int>(std::min<unsigned>(8, std::max(1u, std::thread::hardware_concurrency())));
}

double Trainer::Fit(const PackedDataset& train_data, const PackedDataset* val_data,
                    const PackedDataset* synthesis_bases) {
  train_data.Validate();
  if (synthesis_bases != nullptr) {
    synthesis_bases->Validate();
    TORCH_CHECK(
        synthesis_bases->size() > 0 && train_data.instance_map.defined() &&
            synthesis_bases->Width() == train_data.Width() &&
            synthesis_bases->Height() == train_data.Height(),
        "Fit: synthesis needs base images of the training size and training instance masks");
  }
  TORCH_CHECK(train_data.Width() == model_config_.image_width &&
                  train_data.Height() == model_config_.image_height,
              "Fit: training images are ", train_data.Width(), "x", train_data.Height(),
              ", the model expects ", model_config_.image_width, "x", model_config_.image_height,
              " (resize when packing)");
  std::filesystem::create_directories(train_.out_dir);
  if (TryResume()) {
    std::fprintf(stderr, "resumed from %s at iteration %lld\n", train_.out_dir.c_str(),
                 static_cast<long long>(iteration_));
  }
  const int64_t n = train_data.size();
  const int64_t per_epoch = IterationsPerEpoch(n);
  int64_t total = TotalIterations(n);
  // The run's length under time_budget_s is fixed once, from the rate of its first iterations.
  const bool budgeted = train_.time_budget_s > 0 && train_.max_iterations == 0;
  constexpr int64_t kRateIterations = 30;
  const int64_t batch = std::min<int64_t>(train_.batch_size, n);
  const bool tty = isatty(fileno(stderr)) != 0;
  const int data_threads = DataThreads(train_);
  std::ofstream log(train_.out_dir + "/train_log.jsonl", std::ios::app);
  double last_ap = -1.0;
  const auto start = Clock::now();
  const int64_t start_iteration = iteration_;
  auto last_print = Clock::now() - std::chrono::hours(1);
  double smoothed = -1.0;
  // The batch of iteration `it`: the epoch's seeded order, each sample prepared on data_threads
  // threads. The next batch is prepared while the current one trains (a GPU step is shorter than
  // preparing a batch on one thread).
  auto make_batch = [&](int64_t it) {
    const int64_t pos = it % per_epoch;
    const std::vector<int64_t> order =
        EpochOrder(n, static_cast<uint64_t>(train_.seed), it / per_epoch);
    const std::vector<int64_t> idx(order.begin() + pos * batch, order.begin() + (pos + 1) * batch);
    std::vector<Sample> prepared(idx.size());
    ParallelFor(prepared.size(), data_threads, [&](size_t k) {
      prepared[k] = PrepareTrainingSample(train_, train_data, synthesis_bases, idx[k], it, k);
    });
    Batch b;
    std::vector<torch::Tensor> images;
    for (Sample& sample : prepared) {
      images.push_back(sample.image);
      b.boxes.push_back(std::move(sample.boxes));
    }
    b.images = torch::stack(images);
    return b;
  };
  std::future<Batch> next;
  if (iteration_ < total) next = std::async(std::launch::async, make_batch, iteration_);
  while (iteration_ < total) {
    const Batch b = next.get();
    if (iteration_ + 1 < total) next = std::async(std::launch::async, make_batch, iteration_ + 1);
    SetLr(LrAt(iteration_, total));
    const StepStats s = Step(b);
    ++iteration_;
    if (budgeted && iteration_ == start_iteration + kRateIterations) {
      const double elapsed = MsSince(start) / 1000.0, per_iteration = elapsed / kRateIterations;
      // 8 % held back for validation passes and checkpoints.
      const double left = 0.92 * train_.time_budget_s - elapsed;
      total = std::clamp<int64_t>(iteration_ + static_cast<int64_t>(left / per_iteration),
                                  iteration_ + 1, total);
      train_.max_iterations = static_cast<int>(total);
      std::fprintf(stderr,
                   "%stime_budget_s %d: %.1f ms per iteration, the run is %lld iterations\n",
                   tty ? "\n" : "", train_.time_budget_s, 1000.0 * per_iteration,
                   static_cast<long long>(total));
    }
    smoothed = smoothed < 0 ? s.loss : 0.9 * smoothed + 0.1 * s.loss;
    const bool epoch_end = iteration_ % per_epoch == 0;
    const int64_t epoch_done = iteration_ / per_epoch;
    if (train_.progress && (tty || MsSince(last_print) > 10000 || iteration_ == total)) {
      const double elapsed = MsSince(start) / 1000.0;
      const double done = static_cast<double>(iteration_ - start_iteration);
      const double rate = done * static_cast<double>(batch) / std::max(elapsed, 1e-9);
      const double eta = elapsed / std::max(done, 1.0) * static_cast<double>(total - iteration_);
      const int width = 24;
      const int filled = static_cast<int>(width * iteration_ / total);
      std::string bar(static_cast<size_t>(filled), '=');
      bar.resize(width, ' ');
      std::fprintf(
          stderr,
          "%s[%s] %lld/%lld ep %lld loss %.4f (cls %.4f box %.4f) lr %.2e %.1f img/s ETA %s%s",
          tty ? "\r" : "", bar.c_str(), static_cast<long long>(iteration_),
          static_cast<long long>(total), static_cast<long long>(epoch_done), smoothed,
          s.classification, s.box, s.lr, rate, Hms(eta).c_str(), tty ? "  " : "\n");
      std::fflush(stderr);
      last_print = Clock::now();
    }
    const bool last = iteration_ == total;
    const bool validate =
        val_data != nullptr &&
        ((epoch_end && train_.val_every > 0 && epoch_done % train_.val_every == 0) || last);
    if (validate) {
      last_ap = EvaluateAp50(*val_data);
      if (train_.progress)
        std::fprintf(stderr, "%sval AP50 %.4f at iteration %lld\n", tty ? "\n" : "", last_ap,
                     static_cast<long long>(iteration_));
    }
    log << "{\"iteration\":" << iteration_ << ",\"epoch\":" << epoch_done << ",\"loss\":" << s.loss
        << ",\"cls\":" << s.classification << ",\"box\":" << s.box << ",\"lr\":" << s.lr
        << ",\"step_ms\":" << s.step_ms << ",\"match_ms\":" << s.match_ms
        << ",\"unmatched_gt\":" << s.unmatched_gt;
    if (validate) log << ",\"val_ap50\":" << last_ap;  // only where it was measured
    log << "}\n";
    log.flush();
    if ((epoch_end && train_.checkpoint_every > 0 && epoch_done % train_.checkpoint_every == 0) ||
        last) {
      SaveCheckpoint();
    }
  }
  if (train_.progress && tty) std::fprintf(stderr, "\n");
  KeyValues extra{{"iteration", std::to_string(iteration_)}};
  for (const auto& [k, v] : ToKeyValues(train_)) extra.emplace_back("train." + k, v);
  if (last_ap >= 0) extra.emplace_back("val_ap50", std::to_string(last_ap));
  SaveModel(train_.out_dir + "/ffd.safetensors", model_, extra);
  return last_ap;
}

}  // namespace ffd::detector
