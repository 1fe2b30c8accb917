// safetensors files as torch::Tensor: common/safetensors.h reads and writes the format, here its
// tensors become CPU tensors and back.
// FFD weights carry their ModelConfig in __metadata__ (keys "model.*"), see docs/detector.md.
#ifndef FFD_DETECTOR_SAFETENSORS_H_
#define FFD_DETECTOR_SAFETENSORS_H_

#include <string>
#include <utility>
#include <vector>

#include "detector/config.h"
#include "detector/model.h"

namespace ffd::detector {

struct TensorFile {
  std::vector<std::pair<std::string, torch::Tensor>> tensors;  // CPU, contiguous
  KeyValues metadata;

  const torch::Tensor* Find(const std::string& name) const;
  const std::string* FindMetadata(const std::string& key) const;
};

// Writes atomically (temporary file, then rename). Supported dtypes: F64 F32 F16 BF16 I64 I32 I16
// I8 U8 BOOL. Throws std::runtime_error on I/O failure.
void WriteSafetensors(const std::string& path, const TensorFile& file);
// Reads and validates the whole file; a truncated or malformed file throws std::runtime_error
// saying what was expected and what was found.
TensorFile ReadSafetensors(const std::string& path);

// Model weights (parameters and buffers, named as in named_parameters/named_buffers) with the
// model config and `extra` metadata.
void SaveModel(const std::string& path, FfdModel& model, const KeyValues& extra = {});
// Builds the model described by the file's config and loads its weights.
FfdModel LoadModel(const std::string& path);
// Loads weights into an existing model; throws std::runtime_error naming every config key,
// missing or unexpected tensor and shape that does not match.
void LoadWeights(const std::string& path, FfdModel& model);

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_SAFETENSORS_H_
