#include "detector/synthesis.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ffd::detector {
namespace {

// A cut-out instance: pixels and mask cropped to the mask's tight box.
struct Patch {
  torch::Tensor pixels;  // [h, w, 3] uint8
  torch::Tensor mask;    // [h, w] bool
};

// Crops instance `id` of source image `i` to its mask's tight box; empty mask -> undefined pixels.
Patch CutOut(const PackedDataset& sources, int64_t i, const Box& box, int id) {
  const int64_t h = sources.Height(), w = sources.Width();
  const int64_t x0 = std::clamp<int64_t>(static_cast<int64_t>(std::floor(box.x0)), 0, w);
  const int64_t y0 = std::clamp<int64_t>(static_cast<int64_t>(std::floor(box.y0)), 0, h);
  const int64_t x1 = std::clamp<int64_t>(static_cast<int64_t>(std::ceil(box.x1)), 0, w);
  const int64_t y1 = std::clamp<int64_t>(static_cast<int64_t>(std::ceil(box.y1)), 0, h);
  Patch p;
  if (id <= 0 || x1 <= x0 || y1 <= y0) return p;
  const torch::Tensor mask = sources.instance_map[i].slice(0, y0, y1).slice(1, x0, x1).eq(id);
  const torch::Tensor rows = mask.any(1).nonzero(), cols = mask.any(0).nonzero();
  if (rows.numel() == 0) return p;
  const int64_t r0 = rows.min().item<int64_t>(), r1 = rows.max().item<int64_t>() + 1;
  const int64_t c0 = cols.min().item<int64_t>(), c1 = cols.max().item<int64_t>() + 1;
  p.mask = mask.slice(0, r0, r1).slice(1, c0, c1).contiguous();
  p.pixels = sources.images[i].slice(0, y0 + r0, y0 + r1).slice(1, x0 + c0, x0 + c1).contiguous();
  return p;
}

}  // namespace

SynthesizedScene SynthesizeScene(const torch::Tensor& base, const PackedDataset& sources,
                                 const SynthesisOptions& options, std::mt19937_64& rng) {
  TORCH_CHECK(base.dim() == 3 && base.size(2) == 3 && base.scalar_type() == torch::kUInt8,
              "SynthesizeScene: base must be [H, W, 3] uint8, got ", base.sizes());
  TORCH_CHECK(sources.instance_map.defined(), "SynthesizeScene: sources need instance masks");
  TORCH_CHECK(options.max_instances >= 1, "SynthesizeScene: max_instances must be >= 1, got ",
              options.max_instances);
  const int64_t h = base.size(0), w = base.size(1);
  std::vector<int64_t> with_instances;
  for (int64_t i = 0; i < sources.size(); ++i) {
    if (!sources.boxes[i].empty()) with_instances.push_back(i);
  }
  SynthesizedScene scene;
  scene.image = base.clone();
  scene.instance_map = torch::zeros({h, w}, torch::kInt16);
  if (with_instances.empty()) return scene;
  const int n_i = static_cast<int>(rng() % static_cast<uint64_t>(options.max_instances));
  for (int t = 0; t < n_i; ++t) {
    const int64_t src = with_instances[rng() % with_instances.size()];
    const size_t k = rng() % sources.boxes[src].size();
    const Patch patch = CutOut(sources, src, sources.boxes[src][k], sources.instance_ids[src][k]);
    if (!patch.pixels.defined()) continue;
    const int64_t ph = patch.mask.size(0), pw = patch.mask.size(1);
    if (ph > h || pw > w) continue;
    for (int attempt = 0; attempt < options.max_attempts; ++attempt) {
      const int64_t x = static_cast<int64_t>(rng() % static_cast<uint64_t>(w - pw + 1));
      const int64_t y = static_cast<int64_t>(rng() % static_cast<uint64_t>(h - ph + 1));
      const Box box{static_cast<float>(x), static_cast<float>(y), static_cast<float>(x + pw),
                    static_cast<float>(y + ph)};
      bool free = true;
      for (const Box& b : scene.boxes) free = free && !Overlaps(b, box);
      if (!free) continue;
      const int16_t id = static_cast<int16_t>(scene.boxes.size() + 1);
      torch::Tensor img = scene.image.slice(0, y, y + ph).slice(1, x, x + pw);
      torch::Tensor map = scene.instance_map.slice(0, y, y + ph).slice(1, x, x + pw);
      img.copy_(torch::where(patch.mask.unsqueeze(2), patch.pixels, img));
      map.masked_fill_(patch.mask, id);
      scene.boxes.push_back(box);
      scene.instance_ids.push_back(id);
      break;
    }
  }
  return scene;
}

PackedDataset SynthesizeDataset(const PackedDataset& bases, const PackedDataset& sources, int count,
                                const SynthesisOptions& options, uint64_t seed) {
  TORCH_CHECK(bases.size() > 0, "SynthesizeDataset: no base images");
  TORCH_CHECK(bases.Width() == sources.Width() && bases.Height() == sources.Height(),
              "SynthesizeDataset: bases are ", bases.Width(), "x", bases.Height(), ", sources ",
              sources.Width(), "x", sources.Height());
  PackedDataset out;
  std::vector<torch::Tensor> images, maps;
  for (int n = 0; n < count; ++n) {
    std::mt19937_64 rng(DeriveSeed(seed, 4, static_cast<uint64_t>(n)));
    const int64_t b = static_cast<int64_t>(rng() % static_cast<uint64_t>(bases.size()));
    SynthesizedScene s = SynthesizeScene(bases.images[b], sources, options, rng);
    images.push_back(s.image);
    maps.push_back(s.instance_map);
    out.boxes.push_back(std::move(s.boxes));
    out.instance_ids.push_back(std::move(s.instance_ids));
  }
  out.images = torch::stack(images);
  out.instance_map = torch::stack(maps);
  return out;
}

}  // namespace ffd::detector
