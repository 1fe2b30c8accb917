#include "eval/metrics/pr_curves.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#ifdef FFDTB_HAVE_OPENCV
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#endif

#include "common/file_io.h"

namespace ffd::eval {

std::vector<PrCurveSet> PrCurves(const EvalResult& result,
                                 const std::vector<CocoCategory>& categories) {
  std::vector<PrCurveSet> sets;
  const int a = result.BucketIndex("all");
  if (a < 0) return sets;
  const int m = result.M() - 1;
  const int T = result.T(), R = result.R(), K = result.K();
  for (int k = 0; k < K; ++k) {
    PrCurveSet set;
    set.file_stem = "pr_category_" + std::to_string(result.category_ids[k]);
    set.title = "category " + std::to_string(result.category_ids[k]);
    for (const auto& c : categories) {
      if (c.id == result.category_ids[k] && !c.name.empty()) set.title += " " + c.name;
    }
    set.precision.assign(T, std::vector<double>(R));
    for (int t = 0; t < T; ++t) {
      for (int r = 0; r < R; ++r) set.precision[t][r] = result.Precision(t, r, k, a, m);
    }
    sets.push_back(std::move(set));
  }
  PrCurveSet mean{"pr_all", "all categories (mean)",
                  std::vector<std::vector<double>>(T, std::vector<double>(R))};
  for (int t = 0; t < T; ++t) {
    for (int r = 0; r < R; ++r) {
      double sum = 0;
      int count = 0;
      for (int k = 0; k < K; ++k) {
        const double v = result.Precision(t, r, k, a, m);
        if (v > -1) sum += v, ++count;
      }
      mean.precision[t][r] = count ? sum / count : -1.0;
    }
  }
  sets.push_back(std::move(mean));
  return sets;
}

std::string PrCurveCsv(const EvalResult& result, const PrCurveSet& curves) {
  std::string csv = "recall";
  char cell[64];
  for (double t : result.params.iou_thresholds) {
    std::snprintf(cell, sizeof(cell), ",iou%.2f", t);
    csv += cell;
  }
  csv += "\n";
  for (int r = 0; r < result.R(); ++r) {
    std::snprintf(cell, sizeof(cell), "%.2f", result.params.recall_thresholds[r]);
    csv += cell;
    for (int t = 0; t < result.T(); ++t) {
      std::snprintf(cell, sizeof(cell), ",%.17g", curves.precision[t][r]);
      csv += cell;
    }
    csv += "\n";
  }
  return csv;
}

#ifdef FFDTB_HAVE_OPENCV
bool CanDrawPrCurves() { return true; }

std::string PrCurvePng(const EvalResult& result, const PrCurveSet& curves) {
  const int width = 720, height = 480, left = 60, right = 190, top = 40, bottom = 50;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int pw = width - left - right, ph = height - top - bottom;
  auto to_pixel = [&](double recall, double precision) {
    return cv::Point(left + static_cast<int>(recall * pw + 0.5),
                     top + static_cast<int>((1 - precision) * ph + 0.5));
  };
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  for (int i = 0; i <= 10; ++i) {
    const double v = i / 10.0;
    const cv::Scalar grid(225, 225, 225);
    cv::line(image, to_pixel(v, 0), to_pixel(v, 1), grid, 1);
    cv::line(image, to_pixel(0, v), to_pixel(1, v), grid, 1);
    char label[16];
    std::snprintf(label, sizeof(label), "%.1f", v);
    cv::putText(image, label, to_pixel(v, 0) + cv::Point(-10, 18), font, 0.4, cv::Scalar(0, 0, 0),
                1, cv::LINE_AA);
    cv::putText(image, label, to_pixel(0, v) + cv::Point(-30, 4), font, 0.4, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  cv::rectangle(image, to_pixel(0, 1), to_pixel(1, 0), cv::Scalar(0, 0, 0), 1);
  cv::putText(image, "recall", cv::Point(left + pw / 2 - 20, height - 12), font, 0.5,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(image, "precision", cv::Point(5, top - 12), font, 0.5, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  cv::putText(image, curves.title, cv::Point(left + 80, top - 12), font, 0.5, cv::Scalar(0, 0, 0),
              1, cv::LINE_AA);
  const int T = result.T();
  for (int t = 0; t < T; ++t) {
    // Blue (IoU 0.50) to red (IoU 0.95), BGR.
    const double f = T > 1 ? static_cast<double>(t) / (T - 1) : 0.0;
    const cv::Scalar color(255 * (1 - f), 60, 255 * f);
    for (int r = 1; r < result.R(); ++r) {
      const double p0 = curves.precision[t][r - 1], p1 = curves.precision[t][r];
      if (p0 < 0 || p1 < 0) continue;
      cv::line(image, to_pixel(result.params.recall_thresholds[r - 1], p0),
               to_pixel(result.params.recall_thresholds[r], p1), color, 2, cv::LINE_AA);
    }
    double sum = 0;
    int count = 0;
    for (double p : curves.precision[t]) {
      if (p > -1) sum += p, ++count;
    }
    char label[48];
    std::snprintf(label, sizeof(label), "IoU %.2f AP %.3f", result.params.iou_thresholds[t],
                  count ? sum / count : -1.0);
    const cv::Point at(left + pw + 15, top + 10 + 20 * t);
    cv::line(image, at, at + cv::Point(20, 0), color, 2, cv::LINE_AA);
    cv::putText(image, label, at + cv::Point(26, 5), font, 0.45, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", image, bytes))
    throw std::runtime_error("PNG encoding of " + curves.file_stem + " failed");
  return std::string(bytes.begin(), bytes.end());
}
#else
bool CanDrawPrCurves() { return false; }

std::string PrCurvePng(const EvalResult&, const PrCurveSet& curves) {
  throw std::runtime_error("cannot draw " + curves.file_stem + ".png: built without OpenCV");
}
#endif

std::vector<std::pair<std::string, std::string>> RenderPrCurves(
    const EvalResult& result, const std::vector<CocoCategory>& categories, const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& curves : PrCurves(result, categories)) {
    const std::string stem = (fs::path(dir) / curves.file_stem).string();
    files.emplace_back(stem + ".csv", PrCurveCsv(result, curves));
    if (CanDrawPrCurves()) files.emplace_back(stem + ".png", PrCurvePng(result, curves));
  }
  return files;
}

std::vector<std::string> WritePrCurves(const EvalResult& result,
                                       const std::vector<CocoCategory>& categories,
                                       const std::string& dir) {
  // Everything is rendered in memory first, so a failed render leaves no file behind.
  const auto files = RenderPrCurves(result, categories, dir);
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw std::runtime_error(dir + ": cannot create directory: " + error.message());
  std::vector<std::string> paths;
  for (const auto& [path, bytes] : files) {
    WriteFileAtomic(path, bytes);
    paths.push_back(path);
  }
  return paths;
}

}  // namespace ffd::eval
