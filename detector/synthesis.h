// Occlusion-aware scene synthesis as FFD adapts it (paper, "Occlusion Aware Scene Synthesis"):
// start from a fruit-free base image, draw N_i uniformly from [0, N_max), and N_i times pick a
// random instance of a random source image, cut it out by its mask and paste it at a random place
// where its box overlaps no box pasted before (up to `max_attempts` places are tried, then the
// instance is skipped). Tensor ops only (no OpenCV), so it runs in the LibTorch-only core.
#ifndef FFD_DETECTOR_SYNTHESIS_H_
#define FFD_DETECTOR_SYNTHESIS_H_

#include <cstdint>
#include <random>
#include <vector>

#include "detector/dataset.h"

namespace ffd::detector {

struct SynthesisOptions {
  int max_instances = 100;  // N_max: N_i is drawn from [0, N_max)
  int max_attempts = 20;    // random places tried per instance before it is skipped
};

struct SynthesizedScene {
  torch::Tensor image;         // [H, W, 3] uint8
  torch::Tensor instance_map;  // [H, W] int16, k > 0 the pasted instance k
  std::vector<BoxF> boxes;     // tight boxes of the pasted masks, pairwise non-overlapping
  std::vector<int> instance_ids;
};

// `base`: [H, W, 3] uint8 fruit-free image; `sources` must carry instance_map.
SynthesizedScene SynthesizeScene(const torch::Tensor& base, const PackedDataset& sources,
                                 const SynthesisOptions& options, std::mt19937_64& rng);

// `count` scenes on bases drawn from `bases` (their boxes are ignored), seeded.
PackedDataset SynthesizeDataset(const PackedDataset& bases, const PackedDataset& sources, int count,
                                const SynthesisOptions& options, uint64_t seed);

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_SYNTHESIS_H_
