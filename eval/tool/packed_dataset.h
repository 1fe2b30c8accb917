// FFD's packed training-data format (detector/dataset.h, docs/detector.md) without LibTorch: the
// writer renders datasets straight into training files where OpenCV is absent (the bare GPU
// machine), the reader gives eval/ the images to run detectors on. detector::LoadPackedDataset
// reads what the writer writes.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/box.h"

namespace ffd::eval {

class PackedDatasetWriter {
 public:
  // Every image is width x height RGB; `instance_maps` adds the int16 instance_map tensor.
  PackedDatasetWriter(int width, int height, bool instance_maps);

  // `rgb`: height x width x 3, row 0 at the top. `boxes` in the format's float with, per box, its
  // value in `instance_map` (height x width, 0 background; required when instance maps are on,
  // else null).
  void AddImage(const unsigned char* rgb, const std::vector<BoxF>& boxes,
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

// The images of a packed file (its other tensors are the trainer's business).
struct PackedImages {
  int count = 0, width = 0, height = 0;
  std::vector<unsigned char> rgb;  // count x height x width x 3
  const unsigned char* Image(int i) const {
    return rgb.data() + static_cast<std::size_t>(i) * width * height * 3;
  }
};
// Throws std::runtime_error naming `path` when it is not a packed file or is truncated.
PackedImages ReadPackedImages(const std::string& path);

}  // namespace ffd::eval
