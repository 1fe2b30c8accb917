// ffdtb detect: runs a registered detector over a COCO folder (annotations.json and the images its
// file_name entries name, or the packed data.safetensors of `ffdtb render-dataset` / `coco-fit`)
// and writes a COCO results list, so every detector is scored by the same
// `ffdtb eval-detections` on the same held-out images (docs/results.md).
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/file_io.h"
#include "common/quantile.h"
#include "detector/registry.h"
#include "eval/effects/image_io.h"
#include "eval/metrics/coco_io.h"
#include "eval/tool/cli.h"
#include "eval/tool/dataset_detect.h"

namespace ffd::eval {
namespace {

struct DetectArgs {
  std::string dataset, out;
  detector::DetectorSpec spec{"color", "", 0.05f, ""};
  int max_dets = 100;
  int previews = 0;
};

// Detections drawn from this score on: the previews show what a user would act on, not the
// long tail the AP integrates over.
constexpr double kPreviewScore = 0.3;

// The folder's first `count` image files (not packed entries), twice their size, with their
// ground truth (green; ignored or crowd: orange) and the detections at kPreviewScore or above
// (red), as PNGs in `dir`; returns how many were written.
int WritePreviews(const std::string& folder, const DatasetDetections& r, int count,
                  const std::string& dir) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  auto corner = [](double x, double y) {
    return cv::Point(static_cast<int>(2 * x), static_cast<int>(2 * y));
  };
  int written = 0;
  for (size_t i = 0; i < r.gt.image_ids.size() && written < count; ++i) {
    const std::string& name = r.gt.file_names[i];
    if (name.empty() || name.find('#') != std::string::npos) continue;  // packed: no file
    const cv::Mat bgr = cv::imread((fs::path(folder) / name).string(), cv::IMREAD_COLOR);
    if (bgr.empty()) continue;
    cv::Mat big;
    cv::resize(bgr, big, cv::Size(), 2, 2, cv::INTER_NEAREST);
    const int64_t id = r.gt.image_ids[i];
    for (const GroundTruthBox& g : r.gt.annotations) {
      if (g.image_id != id) continue;
      const cv::Scalar colour =
          g.ignore || g.iscrowd ? cv::Scalar(0, 160, 255) : cv::Scalar(0, 220, 0);
      cv::rectangle(big, corner(g.bbox.x0, g.bbox.y0), corner(g.bbox.x1, g.bbox.y1), colour, 1);
    }
    for (const Detection& d : r.detections) {
      if (d.image_id != id || d.score < kPreviewScore) continue;
      cv::rectangle(big, corner(d.bbox.x0, d.bbox.y0), corner(d.bbox.x1, d.bbox.y1),
                    cv::Scalar(0, 0, 255), 2);
    }
    WriteImageAtomic((fs::path(dir) / (std::to_string(id) + ".png")).string(), big);
    ++written;
  }
  return written;
}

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
  if (args.previews > 0) {
    const std::string dir = (std::filesystem::path(args.out).parent_path() /
                             (std::filesystem::path(args.out).stem().string() + "_previews"))
                                .string();
    const int n = WritePreviews(args.dataset, r, args.previews, dir);
    std::printf("wrote    %d previews to %s (ground truth green, detections >= %.1f red)\n", n,
                dir.c_str(), kPreviewScore);
  }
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
  cmd->add_option("--previews", args->previews,
                  "Also draw this many images (2x size; ground truth green, detections with score "
                  ">= 0.3 red) as PNGs into OUT's folder, OUT_previews/")
      ->check(CLI::Range(0, 100000));
  cmd->callback([args] { RunDetect(*args); });
}

}  // namespace ffd::eval
