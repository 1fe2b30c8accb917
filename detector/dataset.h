// The packed training-data format the core reads without OpenCV (docs/detector.md): a safetensors
// file with metadata format = "ffd-dataset", format_version = "1" and tensors
//   images       U8  [N, H, W, 3]  RGB, row 0 at the top
//   boxes        F32 [M, 4]        x0 y0 x1 y1 px, all images' boxes concatenated
//   box_image    I32 [M]           image index of each box, non-decreasing
//   box_instance I32 [M]           the box's id in instance_map (0: no mask)
//   instance_map I16 [N, H, W]     optional: 0 background, k > 0 the pixels of instance k
// plus the synthetic disc images used by the tests and benchmarks, and batch assembly.
#ifndef FFD_DETECTOR_DATASET_H_
#define FFD_DETECTOR_DATASET_H_

#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <vector>

#include "detector/box_codec.h"

namespace ffd::detector {

struct PackedDataset {
  torch::Tensor images;                        // [N, H, W, 3] uint8
  torch::Tensor instance_map;                  // [N, H, W] int16, or undefined
  std::vector<std::vector<BoxF>> boxes;        // per image
  std::vector<std::vector<int>> instance_ids;  // per image, per box (0: none)

  int64_t size() const { return images.defined() ? images.size(0) : 0; }
  int Height() const { return static_cast<int>(images.size(1)); }
  int Width() const { return static_cast<int>(images.size(2)); }
  // Throws std::invalid_argument naming the first inconsistency.
  void Validate() const;
};

void SavePackedDataset(const std::string& path, const PackedDataset& data);
PackedDataset LoadPackedDataset(const std::string& path);

// Derived seeds (ARCHITECTURE.md: no global generator): splitmix64 of (seed, stream, index).
uint64_t DeriveSeed(uint64_t seed, uint64_t stream, uint64_t index);

struct DiscDatasetOptions {
  int count = 8;
  int width = 128;  // px
  int height = 96;  // px
  int min_discs = 1;
  int max_discs = 6;       // inclusive
  float min_radius = 5.f;  // px
  float max_radius = 12.f;
  uint64_t seed = 1;
};
// Coloured, non-overlapping discs on uniform noise, with boxes and instance masks that agree.
PackedDataset MakeDiscDataset(const DiscDatasetOptions& options);

struct Batch {
  torch::Tensor images;                  // [B, H, W, 3] uint8
  std::vector<std::vector<BoxF>> boxes;  // per image
};
// Gathers `indices`; images with mirror[i] set are flipped left-right with their boxes.
Batch MakeBatch(const PackedDataset& data, const std::vector<int64_t>& indices,
                const std::vector<bool>& mirror = {});

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_DATASET_H_
