// Writes FFD's packed training-data format (detector/dataset.h, docs/detector.md) without LibTorch,
// so datasets can be rendered straight into training files where OpenCV is absent (the bare GPU
// machine) and no PNG round trip is needed. detector::LoadPackedDataset reads what this writes.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace ffd::eval {

class PackedDatasetWriter {
 public:
  // Every image is width x height RGB; `instance_maps` adds the int16 instance_map tensor.
  PackedDatasetWriter(int width, int height, bool instance_maps);

  // `rgb`: height x width x 3, row 0 at the top. `boxes` x0 y0 x1 y1 px with, per box, its value in
  // `instance_map` (height x width, 0 background; required when instance maps are on, else null).
  void AddImage(const unsigned char* rgb, const std::vector<std::array<float, 4>>& boxes,
                const std::vector<int>& instance_ids, const std::int16_t* instance_map);

  int num_images() const { return num_images_; }
  int num_boxes() const { return static_cast<int>(box_image_.size()); }

  // Writes `path` through a temporary file and a rename; throws std::runtime_error naming it.
  void Write(const std::string& path) const;

 private:
  int width_, height_;
  bool instance_maps_;
  int num_images_ = 0;
  std::vector<unsigned char> images_;
  std::vector<std::int16_t> instance_map_;
  std::vector<float> boxes_;
  std::vector<std::int32_t> box_image_, box_instance_;
};

}  // namespace ffd::eval
