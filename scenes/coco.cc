#include "scenes/coco.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

#include "common/file_io.h"

namespace ffd::scenes {

std::vector<int> EncodeRle(const std::vector<int>& pixels, int width, int height) {
  // Column-major positions of the set pixels, sorted.
  std::vector<long> pos;
  pos.reserve(pixels.size());
  for (const int i : pixels) pos.push_back(static_cast<long>(i % width) * height + i / width);
  std::sort(pos.begin(), pos.end());
  std::vector<int> counts;
  long cursor = 0;  // next column-major position not yet covered
  size_t k = 0;
  while (k < pos.size()) {
    counts.push_back(static_cast<int>(pos[k] - cursor));  // zeros
    long run = 1;
    while (k + run < pos.size() && pos[k + run] == pos[k] + run) ++run;
    counts.push_back(static_cast<int>(run));
    cursor = pos[k] + run;
    k += run;
  }
  const long total = static_cast<long>(width) * height;
  if (cursor < total || counts.empty()) counts.push_back(static_cast<int>(total - cursor));
  return counts;
}

std::vector<int> DecodeRle(const std::vector<int>& counts, int width, int height) {
  if (width <= 0 || height <= 0)
    throw std::invalid_argument("RLE of a " + std::to_string(width) + " x " +
                                std::to_string(height) + " image: sizes must be positive");
  long total = 0;
  for (const int c : counts) {
    if (c < 0) throw std::invalid_argument("RLE count " + std::to_string(c) + " is negative");
    total += c;
    if (total > static_cast<long>(width) * height)
      throw std::invalid_argument("RLE counts cover more than the " + std::to_string(width) +
                                  " x " + std::to_string(height) + " image");
  }
  std::vector<int> pixels;
  long cursor = 0;
  for (size_t k = 0; k < counts.size(); ++k) {
    if (k % 2 == 1) {
      for (long p = cursor; p < cursor + counts[k]; ++p) {
        const long u = p / height, v = p % height;
        pixels.push_back(static_cast<int>(v * width + u));
      }
    }
    cursor += counts[k];
  }
  std::sort(pixels.begin(), pixels.end());
  return pixels;
}

CocoBuilder::CocoBuilder() {
  json_ = {{"info", nlohmann::json::object()},
           {"licenses", nlohmann::json::array()},
           {"images", nlohmann::json::array()},
           {"annotations", nlohmann::json::array()},
           {"categories", {{{"id", 1}, {"name", "fruit"}, {"supercategory", "fruit"}}}}};
}

int CocoBuilder::AddImage(const CocoImageInfo& image, const GroundTruth& gt) {
  const int image_id = next_image_id_++;
  int fully_occluded = 0, instance = 0;
  for (const FruitLabel& l : gt.fruit) {
    if (l.visible_pixels == 0) {
      ++fully_occluded;
      continue;
    }
    ++instance;
    const double x = l.box.x0, y = l.box.y0, bw = l.box.x1 - l.box.x0, bh = l.box.y1 - l.box.y0;
    json_["annotations"].push_back(
        {{"id", next_annotation_id_++},
         {"image_id", image_id},
         {"category_id", 1},
         {"bbox", {x, y, bw, bh}},
         {"area", l.visible_pixels},
         {"iscrowd", 0},
         {"segmentation",
          {{"counts", EncodeRle(l.pixels, gt.width, gt.height)}, {"size", {gt.height, gt.width}}}},
         {"ignore", l.ignore ? 1 : 0},
         {"visible_fraction", l.visible_fraction},
         {"distance", l.distance},
         {"on_ground", l.on_ground ? 1 : 0},
         {"truncated", l.truncated ? 1 : 0},
         {"fruit_index", l.fruit},
         {"mask_value", instance}});
  }
  json_["images"].push_back({{"id", image_id},
                             {"file_name", image.file_name},
                             {"base_file_name", image.base_file_name},
                             {"mask_file_name", image.mask_file_name},
                             {"width", gt.width},
                             {"height", gt.height},
                             {"scene_type", image.scene_type},
                             {"scene_seed", image.scene_seed},
                             {"view", image.view},
                             {"fully_occluded", fully_occluded},
                             {"camera", image.camera}});
  return image_id;
}

void CocoBuilder::Write(const std::string& path) const {
  WriteFileAtomic(path, json_.dump() + "\n");
}

nlohmann::json LoadCocoJson(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read COCO file " + path);
  // Bounded nesting: a deep file would otherwise exhaust the stack (eval's ParseJson does the
  // same).
  constexpr int kMaxDepth = 64;
  try {
    return nlohmann::json::parse(in, [&](int depth, nlohmann::json::parse_event_t,
                                         nlohmann::json&) {
      if (depth > kMaxDepth)
        throw std::runtime_error(path + ": JSON nested deeper than " + std::to_string(kMaxDepth));
      return true;
    });
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not valid JSON: " + e.what());
  }
}

std::vector<std::string> CheckCoco(const nlohmann::json& coco) {
  std::vector<std::string> problems;
  std::map<int, std::pair<int, int>> images;  // id -> width, height
  int expected = 1;
  for (const auto& im : coco.at("images")) {
    const int id = im.at("id");
    if (id != expected)
      problems.push_back("image id " + std::to_string(id) + ", expected " +
                         std::to_string(expected));
    ++expected;
    images[id] = {im.at("width"), im.at("height")};
  }
  expected = 1;
  for (const auto& a : coco.at("annotations")) {
    const int id = a.at("id");
    const std::string where = "annotation " + std::to_string(id);
    if (id != expected)
      problems.push_back(where + ": id out of sequence, expected " + std::to_string(expected));
    ++expected;
    const auto it = images.find(a.at("image_id").get<int>());
    if (it == images.end()) {
      problems.push_back(where + ": unknown image_id");
      continue;
    }
    const auto [w, h] = it->second;
    const auto& seg = a.at("segmentation");
    const auto& size = seg.at("size");
    if (!size.is_array() || size.size() != 2 || size[0] != h || size[1] != w)
      problems.push_back(where + ": RLE size differs from image");
    const auto& b = a.at("bbox");
    if (!b.is_array() || b.size() != 4) {
      problems.push_back(where + ": bbox " + b.dump() + " is not [x, y, w, h]");
      continue;
    }
    std::vector<int> pixels;
    try {
      pixels = DecodeRle(seg.at("counts").get<std::vector<int>>(), w, h);
    } catch (const std::invalid_argument& e) {
      problems.push_back(where + ": " + e.what());
      continue;
    }
    if (static_cast<int>(pixels.size()) != a.at("area").get<int>()) {
      problems.push_back(where + ": area " + std::to_string(a.at("area").get<int>()) +
                         " != mask pixels " + std::to_string(pixels.size()));
    }
    if (pixels.empty()) continue;
    int x0 = w, y0 = h, x1 = -1, y1 = -1;
    for (const int i : pixels) {
      x0 = std::min(x0, i % w);
      x1 = std::max(x1, i % w);
      y0 = std::min(y0, i / w);
      y1 = std::max(y1, i / w);
    }
    if (b[0] != x0 || b[1] != y0 || b[2] != x1 + 1 - x0 || b[3] != y1 + 1 - y0) {
      problems.push_back(where + ": bbox " + b.dump() + " != mask extent [" + std::to_string(x0) +
                         "," + std::to_string(y0) + "," + std::to_string(x1 + 1 - x0) + "," +
                         std::to_string(y1 + 1 - y0) + "]");
    }
    const double vf = a.at("visible_fraction");
    if (!(vf >= 0 && vf <= 1)) problems.push_back(where + ": visible_fraction outside [0, 1]");
  }
  return problems;
}

DatasetStats ComputeStats(const nlohmann::json& coco, double bin_width) {
  DatasetStats s;
  s.bin_width = bin_width;
  s.images = static_cast<int>(coco.at("images").size());
  double sw = 0, sh = 0, ss = 0;
  for (const auto& a : coco.at("annotations")) {
    if (a.value("ignore", 0)) {
      ++s.ignored;
      continue;
    }
    const auto& box = a.at("bbox");
    if (!box.is_array() || box.size() != 4 || !box[2].is_number() || !box[3].is_number())
      throw std::runtime_error("annotation " + a.value("id", nlohmann::json()).dump() +
                               ": bbox must be [x, y, w, h], got " + box.dump());
    const double w = box[2], h = box[3];
    if (!(w >= 0 && h >= 0 && std::isfinite(w * h)))
      throw std::runtime_error("annotation " + a.value("id", nlohmann::json()).dump() +
                               ": bbox width and height must be finite and >= 0, got " +
                               box.dump());
    ++s.instances;
    sw += w;
    sh += h;
    const double size = std::sqrt(w * h);
    ss += size;
    const size_t bin = static_cast<size_t>(size / bin_width);
    if (s.histogram.size() <= bin) s.histogram.resize(bin + 1, 0);
    ++s.histogram[bin];
  }
  if (s.instances > 0) {
    s.mean_width = sw / s.instances;
    s.mean_height = sh / s.instances;
    s.mean_size = ss / s.instances;
  }
  if (s.images > 0) s.instances_per_image = static_cast<double>(s.instances) / s.images;
  return s;
}

std::string DatasetStats::ToText() const {
  char buf[256];
  std::string out;
  std::snprintf(
      buf, sizeof(buf),
      "images              %d\ninstances           %d (+%d ignored)\ninstances per image %.2f\n"
      "mean instance size  %.1f x %.1f px (mean sqrt(w h) %.1f px)\nsize histogram (sqrt(w h), "
      "px):\n",
      images, instances, ignored, instances_per_image, mean_width, mean_height, mean_size);
  out += buf;
  int peak = 1;
  for (int c : histogram) peak = std::max(peak, c);
  for (size_t k = 0; k < histogram.size(); ++k) {
    std::snprintf(buf, sizeof(buf), "  %3.0f-%-3.0f %6d ", k * bin_width, (k + 1) * bin_width,
                  histogram[k]);
    out +=
        buf + std::string(static_cast<size_t>(std::lround(50.0 * histogram[k] / peak)), '#') + "\n";
  }
  return out;
}

}  // namespace ffd::scenes
