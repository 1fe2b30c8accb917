// Occlusion-aware scene synthesis: no overlapping boxes, masks match boxes, N_i < N_max.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "detector/augment.h"
#include "detector/synthesis.h"

namespace ffd::detector {
namespace {

TEST(SynthesisTest, NeverOverlapsBoxesAndMasksMatchBoxes) {
  DiscDatasetOptions src;
  src.count = 6;
  src.max_discs = 8;
  src.seed = 21;
  const PackedDataset sources = MakeDiscDataset(src);
  DiscDatasetOptions base = src;
  base.min_discs = 0;
  base.max_discs = 0;  // fruit-free noise
  base.seed = 22;
  const PackedDataset bases = MakeDiscDataset(base);
  SynthesisOptions options;
  options.max_instances = 30;
  const PackedDataset scenes = SynthesizeDataset(bases, sources, 12, options, 5);
  ASSERT_NO_THROW(scenes.Validate());
  size_t total = 0;
  for (int64_t i = 0; i < scenes.size(); ++i) {
    const auto& boxes = scenes.boxes[i];
    EXPECT_LT(static_cast<int>(boxes.size()), options.max_instances);
    total += boxes.size();
    for (size_t k = 0; k < boxes.size(); ++k) {
      for (size_t l = 0; l < k; ++l) EXPECT_FALSE(Overlaps(boxes[k], boxes[l])) << k << " " << l;
      const torch::Tensor mask = scenes.instance_map[i].eq(scenes.instance_ids[i][k]);
      const torch::Tensor ys = mask.any(1).nonzero(), xs = mask.any(0).nonzero();
      ASSERT_GT(ys.numel(), 0);
      EXPECT_EQ(xs.min().item<int64_t>(), static_cast<int64_t>(boxes[k].x0));
      EXPECT_EQ(xs.max().item<int64_t>() + 1, static_cast<int64_t>(boxes[k].x1));
      EXPECT_EQ(ys.min().item<int64_t>(), static_cast<int64_t>(boxes[k].y0));
      EXPECT_EQ(ys.max().item<int64_t>() + 1, static_cast<int64_t>(boxes[k].y1));
    }
    // Outside the masks the base image is untouched.
    const torch::Tensor background = scenes.instance_map[i].eq(0).unsqueeze(2).expand({-1, -1, 3});
    bool some_base_agrees = false;
    for (int64_t j = 0; j < bases.size(); ++j) {
      some_base_agrees =
          some_base_agrees || torch::equal(scenes.images[i].masked_select(background),
                                           bases.images[j].masked_select(background));
    }
    EXPECT_TRUE(some_base_agrees);
  }
  EXPECT_GT(total, 0u);
  // Same seed, same scenes.
  const PackedDataset again = SynthesizeDataset(bases, sources, 12, options, 5);
  EXPECT_TRUE(torch::equal(again.images, scenes.images));
}

// Training augments synthesized scenes (synthesis, then rotation/scale/shift/mirror): their boxes
// must still be the tight boxes of their masks afterwards.
TEST(SynthesisTest, AugmentedSynthesizedScenesKeepBoxesOnTheirMasks) {
  DiscDatasetOptions src;
  src.count = 4;
  src.max_discs = 8;
  src.seed = 31;
  const PackedDataset sources = MakeDiscDataset(src);
  DiscDatasetOptions base = src;
  base.min_discs = base.max_discs = 0;
  base.seed = 32;
  const PackedDataset bases = MakeDiscDataset(base);
  SynthesisOptions options;
  options.max_instances = 40;
  std::mt19937_64 rng(7);
  AugmentOptions augment;
  augment.colour_p = 1.0;
  size_t checked = 0;
  for (int k = 0; k < 8; ++k) {
    SynthesizedScene scene = SynthesizeScene(bases.images[k % bases.size()], sources, options, rng);
    const Sample a =
        Augment({scene.image, scene.instance_map, scene.boxes, scene.instance_ids}, augment, rng);
    for (size_t i = 0; i < a.boxes.size(); ++i) {
      const torch::Tensor mask = a.instance_map.eq(a.instance_ids[i]);
      const torch::Tensor ys = mask.any(1).nonzero(), xs = mask.any(0).nonzero();
      ASSERT_GT(ys.numel(), 0);
      EXPECT_EQ(xs.min().item<int64_t>(), static_cast<int64_t>(a.boxes[i].x0));
      EXPECT_EQ(xs.max().item<int64_t>() + 1, static_cast<int64_t>(a.boxes[i].x1));
      EXPECT_EQ(ys.min().item<int64_t>(), static_cast<int64_t>(a.boxes[i].y0));
      EXPECT_EQ(ys.max().item<int64_t>() + 1, static_cast<int64_t>(a.boxes[i].y1));
      ++checked;
    }
  }
  EXPECT_GT(checked, 20u);
}

}  // namespace
}  // namespace ffd::detector
