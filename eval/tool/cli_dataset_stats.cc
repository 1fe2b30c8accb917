// ffdtb dataset-stats DIR: the paper's dataset statistics (average instance size, instances per
// image, size histogram) of a COCO dataset, as text and as a PNG bar chart
// (DIR/size_histogram.png).
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "eval/effects/image_io.h"
#include "eval/tool/cli.h"
#include "scenes/coco.h"

namespace ffd::eval {
namespace {

struct StatsArgs {
  std::string dir;
  double bin = 4;
  std::string plot;  // default DIR/size_histogram.png; "none" to skip
  bool check = false;
};

cv::Mat Plot(const scenes::DatasetStats& s) {
  const int bins = std::max<int>(1, static_cast<int>(s.histogram.size()));
  const int bar = 24, left = 50, bottom = 40, top = 30, height = 240;
  cv::Mat img(height + top + bottom, left + bins * bar + 20, CV_8UC3, cv::Scalar(255, 255, 255));
  int peak = 1;
  for (const int c : s.histogram) peak = std::max(peak, c);
  for (int k = 0; k < static_cast<int>(s.histogram.size()); ++k) {
    const int h =
        static_cast<int>(std::lround(static_cast<double>(height) * s.histogram[k] / peak));
    cv::rectangle(img, cv::Point(left + k * bar + 2, top + height - h),
                  cv::Point(left + (k + 1) * bar - 2, top + height), cv::Scalar(60, 120, 200),
                  cv::FILLED);
    if (k % 2 == 0) {
      cv::putText(img, std::to_string(static_cast<int>(k * s.bin_width)),
                  cv::Point(left + k * bar, top + height + 15), cv::FONT_HERSHEY_SIMPLEX, 0.35,
                  cv::Scalar(0, 0, 0));
    }
  }
  cv::line(img, cv::Point(left, top + height), cv::Point(left + bins * bar, top + height),
           cv::Scalar(0, 0, 0));
  cv::putText(img, "instance size sqrt(w h) [px]", cv::Point(left, top + height + 32),
              cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0));
  cv::putText(img, "max " + std::to_string(peak), cv::Point(5, top + 5), cv::FONT_HERSHEY_SIMPLEX,
              0.35, cv::Scalar(0, 0, 0));
  char title[128];
  std::snprintf(title, sizeof(title), "%d images, %.1f inst/img, mean %.1fx%.1f px", s.images,
                s.instances_per_image, s.mean_width, s.mean_height);
  cv::putText(img, title, cv::Point(left, 18), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  return img;
}

void RunStats(const StatsArgs& args) {
  namespace fs = std::filesystem;
  const fs::path dir(args.dir);
  const nlohmann::json coco = scenes::LoadCocoJson((dir / "annotations.json").string());
  const scenes::DatasetStats stats = scenes::ComputeStats(coco, args.bin);
  std::cout << "dataset             " << dir.string() << "\n" << stats.ToText();
  if (args.check) {
    const auto problems = scenes::CheckCoco(coco);
    for (const auto& p : problems) std::cout << "problem: " << p << "\n";
    std::cout << "check               "
              << (problems.empty() ? "consistent" : std::to_string(problems.size()) + " problems")
              << "\n";
    if (!problems.empty())
      throw std::runtime_error("dataset-stats --check: the COCO file is inconsistent");
  }
  if (args.plot != "none") {
    const std::string path = args.plot.empty() ? (dir / "size_histogram.png").string() : args.plot;
    WriteImageAtomic(path, Plot(stats));
    std::cout << "wrote               " << path << "\n";
  }
}

}  // namespace

void AddDatasetStatsCommand(CLI::App& app) {
  auto args = std::make_shared<StatsArgs>();
  CLI::App* cmd = app.add_subcommand(
      "dataset-stats", "Instance size, instances per image and size histogram of a COCO dataset");
  cmd->add_option("dir", args->dir, "Dataset folder holding annotations.json")->required();
  cmd->add_option("--bin", args->bin, "Histogram bin width in px")
      ->capture_default_str()
      ->check(CLI::Range(0.5, 1000.0));
  cmd->add_option("--plot", args->plot,
                  "PNG plot path (default DIR/size_histogram.png; none to skip)");
  cmd->add_flag("--check", args->check, "Also check ids, areas and boxes against the masks");
  cmd->callback([args] { RunStats(*args); });
}

}  // namespace ffd::eval
