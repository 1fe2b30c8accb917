#include "detector/synthesis.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace ffd::detector {
namespace {

// A cut-out instance: pixels and mask cropped to the mask's tight box.
struct Patch {
  int64_t w = 0, h = 0;
  std::vector<uint8_t> pixels;  // [h, w, 3]
  std::vector<uint8_t> mask;    // [h, w], 1 inside the instance
};

// Crops instance `id` of source image `i` to its mask's tight box; empty mask -> empty patch.
// Plain loops over the source tensors: this runs for every pasted instance of every synthesized
// training sample, where per-op tensor overhead dominated.
Patch CutOut(const PackedDataset& sources, int64_t i, const BoxF& box, int id) {
  const int64_t h = sources.Height(), w = sources.Width();
  const int64_t x0 = std::clamp<int64_t>(static_cast<int64_t>(std::floor(box.x0)), 0, w);
  const int64_t y0 = std::clamp<int64_t>(static_cast<int64_t>(std::floor(box.y0)), 0, h);
  const int64_t x1 = std::clamp<int64_t>(static_cast<int64_t>(std::ceil(box.x1)), 0, w);
  const int64_t y1 = std::clamp<int64_t>(static_cast<int64_t>(std::ceil(box.y1)), 0, h);
  Patch p;
  if (id <= 0 || x1 <= x0 || y1 <= y0) return p;
  const int16_t* map = sources.instance_map.data_ptr<int16_t>() + i * h * w;
  const uint8_t* image = sources.images.data_ptr<uint8_t>() + i * h * w * 3;
  int64_t c0 = x1, r0 = y1, c1 = x0, r1 = y0;  // the mask's tight box, exclusive ends
  for (int64_t y = y0; y < y1; ++y) {
    for (int64_t x = x0; x < x1; ++x) {
      if (map[y * w + x] != id) continue;
      c0 = std::min(c0, x);
      r0 = std::min(r0, y);
      c1 = std::max(c1, x + 1);
      r1 = std::max(r1, y + 1);
    }
  }
  if (c1 <= c0) return p;
  p.w = c1 - c0;
  p.h = r1 - r0;
  p.pixels.resize(static_cast<size_t>(p.w * p.h * 3));
  p.mask.resize(static_cast<size_t>(p.w * p.h));
  for (int64_t y = 0; y < p.h; ++y) {
    for (int64_t x = 0; x < p.w; ++x) {
      const int64_t src = (r0 + y) * w + c0 + x, dst = y * p.w + x;
      p.mask[static_cast<size_t>(dst)] = map[src] == id ? 1 : 0;
      for (int c = 0; c < 3; ++c) {
        p.pixels[static_cast<size_t>(dst * 3 + c)] = image[src * 3 + c];
      }
    }
  }
  return p;
}

}  // namespace

SynthesizedScene SynthesizeScene(const torch::Tensor& base, const PackedDataset& sources,
                                 const SynthesisOptions& options, std::mt19937_64& rng) {
  TORCH_CHECK(base.dim() == 3 && base.size(2) == 3 && base.scalar_type() == torch::kUInt8,
              "SynthesizeScene: base must be [H, W, 3] uint8, got ", base.sizes());
  TORCH_CHECK(sources.instance_map.defined(), "SynthesizeScene: sources need instance masks");
  TORCH_CHECK(sources.images.is_contiguous() && sources.instance_map.is_contiguous(),
              "SynthesizeScene: source tensors must be contiguous");
  TORCH_CHECK(options.max_instances >= 1, "SynthesizeScene: max_instances must be >= 1, got ",
              options.max_instances);
  const int64_t h = base.size(0), w = base.size(1);
  std::vector<int64_t> with_instances;
  for (int64_t i = 0; i < sources.size(); ++i) {
    if (!sources.boxes[i].empty()) with_instances.push_back(i);
  }
  SynthesizedScene scene;
  scene.image = base.contiguous().clone();
  scene.instance_map = torch::zeros({h, w}, torch::kInt16);
  if (with_instances.empty()) return scene;
  uint8_t* image = scene.image.data_ptr<uint8_t>();
  int16_t* map = scene.instance_map.data_ptr<int16_t>();
  const int n_i = static_cast<int>(rng() % static_cast<uint64_t>(options.max_instances));
  for (int t = 0; t < n_i; ++t) {
    const int64_t src = with_instances[rng() % with_instances.size()];
    const size_t k = rng() % sources.boxes[src].size();
    const Patch patch = CutOut(sources, src, sources.boxes[src][k], sources.instance_ids[src][k]);
    if (patch.mask.empty()) continue;
    const int64_t ph = patch.h, pw = patch.w;
    if (ph > h || pw > w) continue;
    for (int attempt = 0; attempt < options.max_attempts; ++attempt) {
      const int64_t x = static_cast<int64_t>(rng() % static_cast<uint64_t>(w - pw + 1));
      const int64_t y = static_cast<int64_t>(rng() % static_cast<uint64_t>(h - ph + 1));
      const BoxF box{static_cast<float>(x), static_cast<float>(y), static_cast<float>(x + pw),
                     static_cast<float>(y + ph)};
      bool free = true;
      for (const BoxF& b : scene.boxes) free = free && !Overlaps(b, box);
      if (!free) continue;
      const int16_t id = static_cast<int16_t>(scene.boxes.size() + 1);
      for (int64_t py = 0; py < ph; ++py) {
        for (int64_t px = 0; px < pw; ++px) {
          const int64_t from = py * pw + px, to = (y + py) * w + x + px;
          if (patch.mask[static_cast<size_t>(from)] == 0) continue;
          map[to] = id;
          for (int c = 0; c < 3; ++c) {
            image[to * 3 + c] = patch.pixels[static_cast<size_t>(from * 3 + c)];
          }
        }
      }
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
