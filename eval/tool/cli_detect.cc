// ffdtb detect: runs a registered detector over a dataset folder from `ffdtb render-dataset`
// (either format) and writes a COCO results list, so every detector is scored by the same
// `ffdtb eval-detections` on the same held-out images (docs/results.md).
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/file_io.h"
#include "common/quantile.h"
#include "detector/oracle_detector.h"
#include "detector/registry.h"
#include "eval/metrics/coco_io.h"
#include "eval/tool/cli.h"
#include "eval/tool/packed_dataset.h"

namespace ffd::eval {
namespace {

namespace fs = std::filesystem;

struct DetectArgs {
  std::string dataset, out;
  detector::DetectorSpec spec{"color", "", 0.05f, ""};
  int max_dets = 100;
};

void RunDetect(const DetectArgs& args) {
  const fs::path dir(args.dataset);
  const std::string annotations = (dir / "annotations.json").string();
  if (!fs::is_regular_file(annotations))
    throw std::invalid_argument("detect: " + annotations +
                                " not found (expected a folder from ffdtb render-dataset)");
  const CocoGroundTruth gt = ReadCocoGroundTruth(annotations);
  std::map<int64_t, std::vector<detector::Detection>> gt_boxes;  // for the oracle only
  for (const GroundTruthBox& b : gt.annotations)
    gt_boxes[b.image_id].push_back({{static_cast<float>(b.bbox.x0), static_cast<float>(b.bbox.y0),
                                     static_cast<float>(b.bbox.x1), static_cast<float>(b.bbox.y1)},
                                    1.0f});
  const bool packed = fs::is_regular_file(dir / "data.safetensors");
  PackedImages images;
  if (packed) images = ReadPackedImages((dir / "data.safetensors").string());
  const size_t n = packed ? static_cast<size_t>(images.count) : gt.image_ids.size();
  if (n != gt.image_ids.size())
    throw std::runtime_error("detect: " + args.dataset + " holds " + std::to_string(n) +
                             " packed images but " + std::to_string(gt.image_ids.size()) +
                             " COCO images");
  std::unique_ptr<detector::Detector> det = detector::MakeDetector(args.spec);
  auto* oracle = dynamic_cast<detector::OracleDetector*>(det.get());

  std::ostringstream json;
  json << "[";
  bool first = true;
  std::vector<double> latency;
  char buf[200];
  for (size_t i = 0; i < n; ++i) {
    const int64_t image_id = gt.image_ids[i];
    cv::Mat rgb;
    detector::Image image;
    if (packed) {
      image = {images.Image(static_cast<int>(i)), images.width, images.height, 0};
    } else {
      // render-dataset numbers its PNGs by image id.
      char name[32];
      std::snprintf(name, sizeof(name), "%06lld.png", static_cast<long long>(image_id));
      const std::string path = (dir / "images" / name).string();
      const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
      if (bgr.empty()) throw std::runtime_error("detect: cannot read image " + path);
      cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
      image = {rgb.data, rgb.cols, rgb.rows, static_cast<int>(rgb.step)};
    }
    if (oracle != nullptr) oracle->SetGroundTruth(gt_boxes[image_id]);
    std::vector<detector::Detection> d = det->Detect(image);
    latency.push_back(det->last_latency_ms());
    std::sort(d.begin(), d.end(), [](const auto& a, const auto& b) { return a.score > b.score; });
    if (static_cast<int>(d.size()) > args.max_dets) d.resize(args.max_dets);
    for (const detector::Detection& x : d) {
      std::snprintf(buf, sizeof(buf),
                    "%s\n{\"image_id\": %lld, \"category_id\": 1, \"bbox\": [%.3f, %.3f, %.3f, "
                    "%.3f], \"score\": %.6f}",
                    first ? "" : ",", static_cast<long long>(image_id), x.box.x0, x.box.y0,
                    x.box.x1 - x.box.x0, x.box.y1 - x.box.y0, x.score);
      json << buf;
      first = false;
    }
    std::fprintf(stderr, "\r%zu/%zu images", i + 1, n);
  }
  std::fprintf(stderr, "\n");
  json << "\n]\n";
  WriteFileAtomic(args.out, json.str());
  std::printf("detector %s%s on %zu images of %s: latency median %.2f ms, p90 %.2f ms\n",
              det->name().c_str(), det->uses_ground_truth() ? " (ORACLE: reads ground truth)" : "",
              n, args.dataset.c_str(), n ? Quantile(latency, 0.5) : 0.0,
              n ? Quantile(latency, 0.9) : 0.0);
  std::printf("wrote    %s\n", args.out.c_str());
}

}  // namespace

void AddDetectCommand(CLI::App& app) {
  auto args = std::make_shared<DetectArgs>();
  std::string names;
  for (const auto& name : detector::RegisteredDetectors())
    names += (names.empty() ? "" : ", ") + name;
  CLI::App* cmd = app.add_subcommand(
      "detect", "Run a registered detector over a render-dataset folder; write COCO results");
  cmd->add_option("dataset", args->dataset, "Folder written by ffdtb render-dataset")->required();
  cmd->add_option("--detector", args->spec.name, "Detector: " + names)->capture_default_str();
  cmd->add_option("--weights", args->spec.weights, "Weights file (ffd)");
  cmd->add_option("--config", args->spec.config, "Detector config file");
  cmd->add_option("--score-threshold", args->spec.score_threshold,
                  "Drop detections below this score")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--max-dets", args->max_dets, "Keep the best N per image")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--out", args->out, "COCO results JSON to write")->required();
  cmd->callback([args] { RunDetect(*args); });
}

}  // namespace ffd::eval
