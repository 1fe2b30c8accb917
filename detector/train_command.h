// The training commands shared by `ffd_train` (LibTorch only, the bare GPU machine) and `ffdtb`
// (everywhere else), so both run exactly the same code. Torch-free header: eval/ includes it.
// `args` are config files and key=value overrides (docs/detector.md), applied in order.
#ifndef FFD_DETECTOR_TRAIN_COMMAND_H_
#define FFD_DETECTOR_TRAIN_COMMAND_H_

#include <string>
#include <vector>

namespace ffd::detector {

struct ModelConfig;
struct TrainConfig;

// Keeps freed tensors in the heap (glibc) so CPU training does not page-fault every iteration.
void TuneAllocatorForTraining();

// Applies each arg in order: "key=value" as an override, anything else as a config file.
void ApplyConfigArgs(const std::vector<std::string>& args, ModelConfig* model, TrainConfig* train);

// Trains (resuming from out_dir when a checkpoint is there) and writes out_dir/ffd.safetensors.
// train_data, val_data and synthesis_bases may each list several packed files, comma separated,
// which are concatenated (e.g. both scene families).
void RunTrainCommand(const std::vector<std::string>& args);

// Times the training data pipeline (PrepareTrainingSample: synthesis + augmentation) on the
// config's train_data and synthesis_bases: ms per sample on one thread with synthesis off and on,
// then samples/s on data_threads threads, as Fit prepares them. `samples=N` sets the count.
void RunBenchDataCommand(const std::vector<std::string>& args);

// Writes `count` synthesized scenes (occlusion-aware synthesis) from fruit-free `bases` and the
// instances of `sources` (packed files) to the packed file `out`.
void RunSynthesizeCommand(const std::string& bases, const std::string& sources,
                          const std::string& out, int count, const std::vector<std::string>& args);

// Runs `weights` on every image of the packed `data` and writes a COCO results list to `out_json`
// (image_id = index + 1, as `ffdtb render-dataset` numbers images; at most max_dets per image,
// best first). `args`: config keys for device/threads plus score_threshold=, max_dets=, batch=.
void RunPredictCommand(const std::string& weights, const std::string& data,
                       const std::string& out_json, const std::vector<std::string>& args);

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_TRAIN_COMMAND_H_
