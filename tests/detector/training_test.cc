// Slow: a tiny CPU training run overfits a few synthetic images to AP50 > 0.9.
// For this test only, images are 128x96 (12 tiles of 32 px) and the backbone is narrower than the
// paper's ({8,16,32,64,128} channels), to stay well inside CI time on 2 cores.
#include <gtest/gtest.h>
#include <malloc.h>
#include <torch/torch.h>

#include <chrono>
#include <cstdio>

#include "detector/dataset.h"
#include "detector/trainer.h"

namespace ffd::detector {
namespace {

TEST(TrainingTest, OverfitsSyntheticDiscsToHighAp50) {
#ifdef __GLIBC__
  // As ffd_train does: keep freed activations in the heap (far fewer page faults per step).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
  ModelConfig mc;
  mc.image_width = 128;
  mc.image_height = 96;
  mc.backbone_channels = {8, 16, 32, 64, 128};
  TrainConfig tc;
  tc.batch_size = 8;
  tc.max_iterations = 300;
  tc.mirror = false;
  tc.progress = false;
  tc.seed = 3;
  DiscDatasetOptions o;  // 8 images of 128x96, 1 to 6 discs of radius 5 to 12 px
  o.seed = 3;
  const PackedDataset data = MakeDiscDataset(o);
  std::vector<int64_t> all;
  for (int64_t i = 0; i < data.size(); ++i) all.push_back(i);
  const Batch batch = MakeBatch(data, all);
  Trainer trainer(mc, tc);
  const auto t0 = std::chrono::steady_clock::now();
  double ap = 0.0;
  for (int it = 0; it < tc.max_iterations; ++it) {
    trainer.SetLr(trainer.LrAt(it, tc.max_iterations));
    const StepStats s = trainer.Step(batch);
    if ((it + 1) % 25 == 0) {
      ap = trainer.EvaluateAp50(data);
      std::printf("iteration %d loss %.4f (cls %.4f box %.4f) AP50 %.3f\n", it + 1, s.loss,
                  s.classification, s.box, ap);
      if (ap > 0.95) break;
    }
  }
  std::printf("%.1f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  EXPECT_GT(ap, 0.9);
}

}  // namespace
}  // namespace ffd::detector
