// ffdtb detect: runs a registered detector over a COCO folder (annotations.json and the images its
// file_name entries name, or the packed data.safetensors of `ffdtb render-dataset` / `coco-fit`)
// and writes a COCO results list, so every detector is scored by the same
// `ffdtb eval-detections` on the same held-out images (docs/results.md).
#include <algorithm>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/file_io.h"
#include "common/quantile.h"
#include "detector/registry.h"
#include "eval/metrics/coco_io.h"
#include "eval/tool/cli.h"
#include "eval/tool/dataset_detect.h"

namespace ffd::eval {
namespace {

struct DetectArgs {
  std::string dataset, out;
  detector::DetectorSpec spec{"color", "", 0.05f, ""};
  int max_dets = 100;
};

void RunDetect(const DetectArgs& args) {
  const DatasetDetections r = DetectDataset(args.dataset, args.spec, args.max_dets, true);
  std::ostringstream json;
  json << "[";
  char buf[200];
  for (size_t i = 0; i < r.detections.size(); ++i) {
    const Detection& x = r.detections[i];
    std::snprintf(buf, sizeof(buf),
                  "%s\n{\"image_id\": %lld, \"category_id\": 1, \"bbox\": [%.3f, %.3f, %.3f, "
                  "%.3f], \"score\": %.6f}",
                  i == 0 ? "" : ",", static_cast<long long>(x.image_id), x.bbox.x0, x.bbox.y0,
                  x.bbox.Width(), x.bbox.Height(), x.score);
    json << buf;
  }
  json << "\n]\n";
  WriteFileAtomic(args.out, json.str());
  std::printf("detector %s%s on %zu images of %s: latency median %.2f ms, p90 %.2f ms\n",
              r.detector_name.c_str(), r.uses_ground_truth ? " (ORACLE: reads ground truth)" : "",
              r.latency_ms.size(), args.dataset.c_str(),
              r.latency_ms.empty() ? 0.0 : Quantile(r.latency_ms, 0.5),
              r.latency_ms.empty() ? 0.0 : Quantile(r.latency_ms, 0.9));
  std::printf("wrote    %s\n", args.out.c_str());
}

}  // namespace

void AddDetectCommand(CLI::App& app) {
  auto args = std::make_shared<DetectArgs>();
  std::string names;
  for (const auto& name : detector::RegisteredDetectors())
    names += (names.empty() ? "" : ", ") + name;
  CLI::App* cmd = app.add_subcommand(
      "detect",
      "Run a registered detector over a COCO folder (any image size); write COCO results");
  cmd->add_option("dataset", args->dataset,
                  "COCO folder: annotations.json, images by file_name (or data.safetensors)")
      ->required();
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
