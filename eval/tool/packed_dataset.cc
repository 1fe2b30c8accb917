#include "eval/tool/packed_dataset.h"

#include <stdexcept>

#include "common/safetensors.h"

namespace ffd::eval {

PackedDatasetWriter::PackedDatasetWriter(int width, int height, bool instance_maps)
    : width_(width), height_(height), instance_maps_(instance_maps) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("packed dataset: bad image size");
}

void PackedDatasetWriter::AddImage(const unsigned char* rgb, const std::vector<BoxF>& boxes,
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
    boxes_.insert(boxes_.end(), {boxes[k].x0, boxes[k].y0, boxes[k].x1, boxes[k].y1});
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
  WriteSafetensorsFile(path, tensors, {{"format", "ffd-dataset"}, {"format_version", "1"}});
}

PackedImages ReadPackedImages(const std::string& path) {
  const SafetensorsFile file = ReadSafetensorsHeader(path);  // the images alone are read
  const std::string* format = file.FindMetadata("format");
  const SafetensorsEntry* images = file.Find("images");
  if (format == nullptr || *format != "ffd-dataset" || images == nullptr)
    throw std::runtime_error("packed dataset: '" + path + "' is not an FFD packed dataset");
  const std::vector<std::int64_t>& shape = images->shape;
  // The reader bounds each size and its bytes; these bounds keep an image's index arithmetic in
  // int and the images plausible.
  const bool sizes_ok = shape.size() == 4 && shape[0] <= (1 << 24) && shape[1] >= 1 &&
                        shape[1] <= 8192 && shape[2] >= 1 && shape[2] <= 8192 && shape[3] == 3;
  if (images->dtype != "U8" || !sizes_ok) {
    throw std::runtime_error("packed dataset: '" + path +
                             "': images must be U8 [N, H, W, 3] (H, W in [1, 8192])");
  }
  PackedImages out;
  out.count = static_cast<int>(shape[0]);
  out.height = static_cast<int>(shape[1]);
  out.width = static_cast<int>(shape[2]);
  out.rgb.resize(images->end - images->begin);
  ReadSafetensorsTensor(path, file, *images, out.rgb.data());
  return out;
}

}  // namespace ffd::eval
