#include "eval/tool/dataset_detect.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>

#include "detector/oracle_detector.h"
#include "eval/tool/packed_dataset.h"

namespace ffd::eval {

namespace fs = std::filesystem;

DatasetDetections DetectDataset(const std::string& folder, const detector::DetectorSpec& spec,
                                int max_dets, bool progress) {
  const fs::path dir(folder);
  const std::string annotations = (dir / "annotations.json").string();
  if (!fs::is_regular_file(annotations))
    throw std::invalid_argument(annotations +
                                " not found (expected a COCO folder: annotations.json beside the "
                                "images)");
  DatasetDetections out;
  out.gt = ReadCocoGroundTruth(annotations);
  const CocoGroundTruth& gt = out.gt;
  std::map<int64_t, std::vector<ffd::Detection>> gt_boxes;  // for the oracle only
  for (const GroundTruthBox& b : gt.annotations) gt_boxes[b.image_id].push_back({b.bbox, 1.0});
  const bool packed = fs::is_regular_file(dir / "data.safetensors");
  PackedImages images;
  if (packed) images = ReadPackedImages((dir / "data.safetensors").string());
  const size_t n = packed ? static_cast<size_t>(images.count) : gt.image_ids.size();
  if (n != gt.image_ids.size())
    throw std::runtime_error(folder + " holds " + std::to_string(n) + " packed images but " +
                             std::to_string(gt.image_ids.size()) + " COCO images");
  std::unique_ptr<detector::Detector> det = detector::MakeDetector(spec);
  auto* oracle = dynamic_cast<detector::OracleDetector*>(det.get());
  out.detector_name = det->name();
  out.uses_ground_truth = det->uses_ground_truth();
  for (size_t i = 0; i < n; ++i) {
    const int64_t image_id = gt.image_ids[i];
    cv::Mat rgb;
    detector::Image image;
    if (packed) {
      image = {images.Image(static_cast<int>(i)), images.width, images.height, 0};
    } else {
      // file_name is relative to the folder; JPEG or PNG of any size (the detector letterboxes
      // other sizes into its input and maps the boxes back).
      const std::string& file = gt.file_names[i];
      if (file.empty())
        throw std::invalid_argument(annotations + ": image id " + std::to_string(image_id) +
                                    " has no \"file_name\"");
      const std::string path = (dir / file).string();
      const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
      if (bgr.empty())
        throw std::runtime_error("cannot read image " + path +
                                 " (expected a JPEG or PNG named by file_name in " + annotations +
                                 ")");
      cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
      image = {rgb.data, rgb.cols, rgb.rows, static_cast<int>(rgb.step)};
    }
    if (oracle != nullptr) oracle->SetGroundTruth(gt_boxes[image_id]);
    std::vector<ffd::Detection> d = det->Detect(image);
    out.latency_ms.push_back(det->last_latency_ms());
    std::sort(d.begin(), d.end(), [](const auto& a, const auto& b) { return a.score > b.score; });
    if (static_cast<int>(d.size()) > max_dets) d.resize(max_dets);
    for (const ffd::Detection& x : d) out.detections.push_back({image_id, 1, x.box, x.score});
    if (progress) std::fprintf(stderr, "\r%zu/%zu images", i + 1, n);
  }
  if (progress) std::fprintf(stderr, "\n");
  return out;
}

}  // namespace ffd::eval
