// FFD training (paper, "Training Hyperparameters"): Adam (0.9, 0.99), lr 1e-3, weight decay 1e-4,
// cosine annealing per iteration, tiled Hungarian matching, seeded, with a progress bar, periodic
// validation AP50, checkpoints and resume. Also the simple AP50 used for validation.
#ifndef FFD_DETECTOR_TRAINER_H_
#define FFD_DETECTOR_TRAINER_H_

#include <torch/torch.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "detector/augment.h"
#include "detector/config.h"
#include "detector/dataset.h"
#include "detector/matcher.h"
#include "detector/model.h"

namespace ffd::detector {

struct StepStats {
  double loss = 0, classification = 0, box = 0;
  int64_t matched = 0, unmatched_gt = 0;
  double lr = 0;
  double match_ms = 0;  // matching alone
  double step_ms = 0;   // whole iteration: forward, matching, loss, backward, Adam step
};

class Trainer {
 public:
  // Seeds torch (torch::manual_seed(train.seed)) before building the model.
  Trainer(const ModelConfig& model, const TrainConfig& train);

  FfdModel& model() { return model_; }
  const TrainConfig& train_config() const { return train_; }
  int64_t iteration() const { return iteration_; }

  // One optimisation step on `batch` at the current learning rate.
  StepStats Step(const Batch& batch);
  // Cosine annealing from lr to min_lr over `total` iterations.
  double LrAt(int64_t iteration, int64_t total) const;
  void SetLr(double lr);
  int64_t IterationsPerEpoch(int64_t dataset_size) const;
  int64_t TotalIterations(int64_t dataset_size) const;

  // The whole run: resumes from out_dir/checkpoint.* when present, trains to TotalIterations,
  // validates every val_every epochs, checkpoints every checkpoint_every epochs, and writes
  // out_dir/ffd.safetensors. Every training sample is augmented (augment.h, the augment_* keys).
  // With `synthesis_bases` (fruit-free images), each training sample is
  // replaced with probability synthesis_p by a scene synthesized on the fly from a random base and
  // the training set's instances (synthesis.h). Returns the last validation AP50 (-1 without
  // validation data).
  double Fit(const PackedDataset& train_data, const PackedDataset* val_data,
             const PackedDataset* synthesis_bases = nullptr);

  // COCO AP at IoU 0.5 (eval/metrics' evaluator, 100 detections an image, as the results tables
  // print it) of the model in eval mode on `data`; -1 when `data` holds no ground truth.
  double EvaluateAp50(const PackedDataset& data, int batch_size = 8);

  void SaveCheckpoint() const;
  // True when a checkpoint was found and loaded (weights, optimiser state, iteration).
  bool TryResume();

 private:
  ModelConfig model_config_;
  TrainConfig train_;
  torch::Device device_;
  FfdModel model_{nullptr};
  std::unique_ptr<torch::optim::Adam> optimizer_;
  int64_t iteration_ = 0;
};

// One training sample as Fit prepares it for slot `slot` of iteration `iteration`: dataset image
// `index`, replaced with probability synthesis_p by a scene synthesized from a random base (when
// `synthesis_bases` is given), then augmented. Deterministic in (train.seed, iteration, slot), so
// samples can be prepared on any number of threads.
Sample PrepareTrainingSample(const TrainConfig& train, const PackedDataset& data,
                             const PackedDataset* synthesis_bases, int64_t index, int64_t iteration,
                             size_t slot);

// Threads preparing samples: train.data_threads, or when 0 the cores (at most 8).
int DataThreads(const TrainConfig& train);

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_TRAINER_H_
