// A registered detector over a whole COCO folder: annotations.json with the images its file_name
// entries name (JPEG or PNG, any size), or the packed data.safetensors that `ffdtb render-dataset`
// and `ffdtb coco-fit` write beside it. Shared by `ffdtb detect` and the gate's real-photo check.
#pragma once

#include <string>
#include <vector>

#include "detector/registry.h"
#include "eval/metrics/coco_io.h"

namespace ffd::eval {

struct DatasetDetections {
  CocoGroundTruth gt;
  std::vector<Detection> detections;  // the best max_dets per image, by score
  std::vector<double> latency_ms;     // per image
  std::string detector_name;
  bool uses_ground_truth = false;  // the oracle: results must say so
};

// Throws std::invalid_argument (no annotations.json, an image without file_name) or
// std::runtime_error (an unreadable image, packed and COCO image counts that differ), naming the
// file. `progress` prints "k/n images" on stderr.
DatasetDetections DetectDataset(const std::string& folder, const detector::DetectorSpec& spec,
                                int max_dets, bool progress);

}  // namespace ffd::eval
