#include "eval/tool/packed_dataset.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "common/file_io.h"

namespace ffd::eval {
namespace {

struct TensorBytes {
  const char* name;
  const char* dtype;
  std::vector<std::int64_t> shape;
  const void* data;
  std::size_t bytes;
};

}  // namespace

PackedDatasetWriter::PackedDatasetWriter(int width, int height, bool instance_maps)
    : width_(width), height_(height), instance_maps_(instance_maps) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("packed dataset: bad image size");
}

void PackedDatasetWriter::AddImage(const unsigned char* rgb,
                                   const std::vector<std::array<float, 4>>& boxes,
                                   const std::vector<int>& instance_ids,
                                   const std::int16_t* instance_map) {
  if (boxes.size() != instance_ids.size())
    throw std::invalid_argument("packed dataset: one instance id per box is needed");
  if (instance_maps_ && instance_map == nullptr)
    throw std::invalid_argument("packed dataset: this writer needs an instance map per image");
  const std::size_t pixels = static_cast<std::size_t>(width_) * height_;
  images_.insert(images_.end(), rgb, rgb + 3 * pixels);
  if (instance_maps_)
    instance_map_.insert(instance_map_.end(), instance_map, instance_map + pixels);
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    boxes_.insert(boxes_.end(), boxes[k].begin(), boxes[k].end());
    box_image_.push_back(num_images_);
    box_instance_.push_back(instance_ids[k]);
  }
  ++num_images_;
}

void PackedDatasetWriter::Write(const std::string& path) const {
  const std::int64_t n = num_images_, m = num_boxes();
  std::vector<TensorBytes> tensors = {
      {"images", "U8", {n, height_, width_, 3}, images_.data(), images_.size()},
      {"boxes", "F32", {m, 4}, boxes_.data(), boxes_.size() * sizeof(float)},
      {"box_image", "I32", {m}, box_image_.data(), box_image_.size() * sizeof(std::int32_t)},
      {"box_instance",
       "I32",
       {m},
       box_instance_.data(),
       box_instance_.size() * sizeof(std::int32_t)}};
  if (instance_maps_) {
    tensors.push_back({"instance_map",
                       "I16",
                       {n, height_, width_},
                       instance_map_.data(),
                       instance_map_.size() * sizeof(std::int16_t)});
  }
  // safetensors: u64 little-endian header length, JSON header, then the tensors' bytes.
  nlohmann::json header = {{"__metadata__", {{"format", "ffd-dataset"}, {"format_version", "1"}}}};
  std::uint64_t offset = 0;
  for (const TensorBytes& t : tensors) {
    header[t.name] = {
        {"dtype", t.dtype}, {"shape", t.shape}, {"data_offsets", {offset, offset + t.bytes}}};
    offset += t.bytes;
  }
  std::string text = header.dump();
  while ((text.size() + 8) % 8 != 0) text.push_back(' ');  // align the data to 8 bytes
  AtomicFile file(path);
  {
    std::ostream& out = file.stream();
    const std::uint64_t length = text.size();
    unsigned char le[8];
    for (int i = 0; i < 8; ++i) le[i] = static_cast<unsigned char>(length >> (8 * i));
    out.write(reinterpret_cast<const char*>(le), 8);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    for (const TensorBytes& t : tensors)
      out.write(static_cast<const char*>(t.data), static_cast<std::streamsize>(t.bytes));
  }
  file.Commit();
}

PackedImages ReadPackedImages(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("packed dataset: cannot open '" + path + "'");
  unsigned char le[8];
  in.read(reinterpret_cast<char*>(le), 8);
  std::uint64_t length = 0;
  for (int i = 0; i < 8; ++i) length |= static_cast<std::uint64_t>(le[i]) << (8 * i);
  const auto size = std::filesystem::file_size(path);
  if (!in || length > size - 8)
    throw std::runtime_error("packed dataset: '" + path + "' is truncated or not safetensors");
  std::string text(length, '\0');
  in.read(text.data(), static_cast<std::streamsize>(length));
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("packed dataset: '" + path + "' header: " + e.what());
  }
  if (header.value("__metadata__", nlohmann::json::object()).value("format", "") != "ffd-dataset" ||
      !header.contains("images")) {
    throw std::runtime_error("packed dataset: '" + path + "' is not an FFD packed dataset");
  }
  const nlohmann::json& images = header["images"];
  const auto shape = images.at("shape").get<std::vector<std::int64_t>>();
  const auto offsets = images.at("data_offsets").get<std::vector<std::uint64_t>>();
  if (images.at("dtype") != "U8" || shape.size() != 4 || shape[3] != 3 || offsets.size() != 2 ||
      offsets[1] - offsets[0] != static_cast<std::uint64_t>(shape[0] * shape[1] * shape[2] * 3) ||
      8 + length + offsets[1] > size) {
    throw std::runtime_error("packed dataset: '" + path +
                             "': images must be U8 [N, H, W, 3] inside the file");
  }
  PackedImages out;
  out.count = static_cast<int>(shape[0]);
  out.height = static_cast<int>(shape[1]);
  out.width = static_cast<int>(shape[2]);
  out.rgb.resize(offsets[1] - offsets[0]);
  in.seekg(static_cast<std::streamoff>(8 + length + offsets[0]));
  in.read(reinterpret_cast<char*>(out.rgb.data()), static_cast<std::streamsize>(out.rgb.size()));
  if (!in) throw std::runtime_error("packed dataset: '" + path + "': read failed");
  return out;
}

}  // namespace ffd::eval
