#include "detector/dataset.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "detector/safetensors.h"

namespace ffd::detector {
namespace {

constexpr const char* kDatasetFormat = "ffd-dataset";

// Uniform in [0, 1) from the top 53 bits (portable, unlike std::uniform_real_distribution).
double Uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

void PackedDataset::Validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("dataset: " + what); };
  if (!images.defined() || images.dim() != 4 || images.size(3) != 3 ||
      images.scalar_type() != torch::kUInt8) {
    fail("images must be [N, H, W, 3] uint8");
  }
  if (static_cast<int64_t>(boxes.size()) != size()) {
    fail("boxes for " + std::to_string(boxes.size()) + " images, images " + std::to_string(size()));
  }
  if (instance_ids.size() != boxes.size()) fail("instance_ids and boxes differ in length");
  for (size_t i = 0; i < boxes.size(); ++i) {
    if (instance_ids[i].size() != boxes[i].size()) {
      fail("image " + std::to_string(i) + ": " + std::to_string(boxes[i].size()) + " boxes, " +
           std::to_string(instance_ids[i].size()) + " instance ids");
    }
  }
  if (instance_map.defined() &&
      (instance_map.dim() != 3 || instance_map.size(0) != size() ||
       instance_map.size(1) != images.size(1) || instance_map.size(2) != images.size(2) ||
       instance_map.scalar_type() != torch::kInt16)) {
    fail("instance_map must be [N, H, W] int16 matching images");
  }
}

void SavePackedDataset(const std::string& path, const PackedDataset& data) {
  data.Validate();
  std::vector<float> boxes;
  std::vector<int32_t> box_image, box_instance;
  for (size_t i = 0; i < data.boxes.size(); ++i) {
    for (size_t k = 0; k < data.boxes[i].size(); ++k) {
      const BoxF& b = data.boxes[i][k];
      boxes.insert(boxes.end(), {b.x0, b.y0, b.x1, b.y1});
      box_image.push_back(static_cast<int32_t>(i));
      box_instance.push_back(data.instance_ids[i][k]);
    }
  }
  const int64_t m = static_cast<int64_t>(box_image.size());
  TensorFile file;
  file.metadata = {{"format", kDatasetFormat}, {"format_version", "1"}};
  file.tensors.emplace_back("images", data.images);
  file.tensors.emplace_back("boxes",
                            torch::from_blob(boxes.data(), {m, 4}, torch::kFloat32).clone());
  file.tensors.emplace_back("box_image",
                            torch::from_blob(box_image.data(), {m}, torch::kInt32).clone());
  file.tensors.emplace_back("box_instance",
                            torch::from_blob(box_instance.data(), {m}, torch::kInt32).clone());
  if (data.instance_map.defined()) file.tensors.emplace_back("instance_map", data.instance_map);
  WriteSafetensors(path, file);
}

PackedDataset LoadPackedDataset(const std::string& path) {
  const TensorFile file = ReadSafetensors(path);
  const std::string* format = file.FindMetadata("format");
  if (format == nullptr || *format != kDatasetFormat) {
    throw std::invalid_argument("dataset: '" + path + "' is not an FFD packed dataset (format '" +
                                (format ? *format : std::string("<missing>")) + "')");
  }
  auto need = [&](const char* name) {
    const torch::Tensor* t = file.Find(name);
    if (t == nullptr) throw std::invalid_argument("dataset: '" + path + "' lacks tensor " + name);
    return *t;
  };
  PackedDataset data;
  data.images = need("images");
  if (const torch::Tensor* map = file.Find("instance_map")) data.instance_map = *map;
  const torch::Tensor boxes = need("boxes"), box_image = need("box_image"),
                      box_instance = need("box_instance");
  const int64_t m = boxes.size(0);
  if (boxes.dim() != 2 || boxes.size(1) != 4 || boxes.scalar_type() != torch::kFloat32 ||
      box_image.numel() != m || box_instance.numel() != m ||
      box_image.scalar_type() != torch::kInt32 || box_instance.scalar_type() != torch::kInt32) {
    throw std::invalid_argument("dataset: '" + path +
                                "': boxes must be F32 [M, 4], box_image and box_instance I32 [M]");
  }
  data.boxes.resize(static_cast<size_t>(data.size()));
  data.instance_ids.resize(static_cast<size_t>(data.size()));
  auto b = boxes.accessor<float, 2>();
  auto bi = box_image.accessor<int32_t, 1>();
  auto bn = box_instance.accessor<int32_t, 1>();
  for (int64_t k = 0; k < m; ++k) {
    if (bi[k] < 0 || bi[k] >= data.size()) {
      throw std::invalid_argument("dataset: '" + path + "': box " + std::to_string(k) +
                                  " names image " + std::to_string(bi[k]) + " of " +
                                  std::to_string(data.size()));
    }
    data.boxes[bi[k]].push_back({b[k][0], b[k][1], b[k][2], b[k][3]});
    data.instance_ids[bi[k]].push_back(bn[k]);
  }
  data.Validate();
  return data;
}

uint64_t DeriveSeed(uint64_t seed, uint64_t stream, uint64_t index) {
  uint64_t z = seed;
  for (uint64_t v : {stream, index}) {
    z += 0x9E3779B97F4A7C15ull + v;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
  }
  return z;
}

PackedDataset MakeDiscDataset(const DiscDatasetOptions& o) {
  const int n = o.count, w = o.width, h = o.height;
  PackedDataset data;
  data.images = torch::empty({n, h, w, 3}, torch::kUInt8);
  data.instance_map = torch::zeros({n, h, w}, torch::kInt16);
  data.boxes.resize(n);
  data.instance_ids.resize(n);
  for (int i = 0; i < n; ++i) {
    std::mt19937_64 rng(DeriveSeed(o.seed, 1, static_cast<uint64_t>(i)));
    uint8_t* img = data.images[i].data_ptr<uint8_t>();
    int16_t* map = data.instance_map[i].data_ptr<int16_t>();
    for (int64_t p = 0; p < static_cast<int64_t>(h) * w * 3; ++p) {
      img[p] = static_cast<uint8_t>(rng() % 160);  // dim noise
    }
    const int discs = o.min_discs + static_cast<int>(rng() % (o.max_discs - o.min_discs + 1));
    std::vector<BoxF> placed;
    for (int attempt = 0; attempt < 200 && static_cast<int>(placed.size()) < discs; ++attempt) {
      const float r =
          o.min_radius + static_cast<float>(Uniform(rng)) * (o.max_radius - o.min_radius);
      const float cx = r + static_cast<float>(Uniform(rng)) * (w - 2 * r);
      const float cy = r + static_cast<float>(Uniform(rng)) * (h - 2 * r);
      const BoxF candidate{cx - r - 1, cy - r - 1, cx + r + 1, cy + r + 1};
      bool free = true;
      for (const BoxF& b : placed) free = free && !Overlaps(b, candidate);
      if (!free) continue;
      placed.push_back(candidate);
      const int16_t id = static_cast<int16_t>(placed.size());
      // Saturated colour: one strong channel, the others low.
      const int strong = static_cast<int>(rng() % 3);
      uint8_t colour[3];
      for (int c = 0; c < 3; ++c) {
        colour[c] = static_cast<uint8_t>(c == strong ? 220 + rng() % 36 : rng() % 60);
      }
      int x_min = w, y_min = h, x_max = -1, y_max = -1;
      for (int y = std::max(0, static_cast<int>(cy - r));
           y <= std::min(h - 1, static_cast<int>(cy + r)); ++y) {
        for (int x = std::max(0, static_cast<int>(cx - r));
             x <= std::min(w - 1, static_cast<int>(cx + r)); ++x) {
          const float dx = x + 0.5f - cx, dy = y + 0.5f - cy;
          if (dx * dx + dy * dy > r * r) continue;
          for (int c = 0; c < 3; ++c) img[(static_cast<int64_t>(y) * w + x) * 3 + c] = colour[c];
          map[static_cast<int64_t>(y) * w + x] = id;
          x_min = std::min(x_min, x);
          y_min = std::min(y_min, y);
          x_max = std::max(x_max, x);
          y_max = std::max(y_max, y);
        }
      }
      // The box is the tight box of the drawn pixels.
      data.boxes[i].push_back({static_cast<float>(x_min), static_cast<float>(y_min),
                               static_cast<float>(x_max + 1), static_cast<float>(y_max + 1)});
      data.instance_ids[i].push_back(id);
    }
  }
  return data;
}

Batch MakeBatch(const PackedDataset& data, const std::vector<int64_t>& indices,
                const std::vector<bool>& mirror) {
  Batch batch;
  std::vector<torch::Tensor> images;
  const float w = static_cast<float>(data.Width());
  for (size_t k = 0; k < indices.size(); ++k) {
    const int64_t i = indices[k];
    TORCH_CHECK(i >= 0 && i < data.size(), "MakeBatch: index ", i, " outside [0, ", data.size(),
                ")");
    const bool flip = k < mirror.size() && mirror[k];
    torch::Tensor img = data.images[i];  // [H, W, 3]
    std::vector<BoxF> boxes = data.boxes[i];
    if (flip) {
      img = img.flip({1});
      for (BoxF& b : boxes) b = {w - b.x1, b.y0, w - b.x0, b.y1};
    }
    images.push_back(img);
    batch.boxes.push_back(std::move(boxes));
  }
  batch.images = torch::stack(images);
  return batch;
}

}  // namespace ffd::detector
