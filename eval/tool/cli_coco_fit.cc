// ffdtb coco-fit: maps any COCO detection folder (file_name relative to it, JPEG or PNG, any image
// size) to the detector's input size, as a COCO folder of PNGs or as FFD's packed training file.
// Three mappings, each exact for the boxes:
//   letterbox  scale to fit inside (aspect kept), centre, pad grey: what `ffdtb detect` does itself
//   crop       scale to cover (only when smaller), keep the centre window
//   tiles      scale to cover (only when smaller), windows at that scale covering the whole image,
//              evenly spaced (a 320x320 photo gives the top and bottom 320x256): every fruit of a
//              training photo is seen at its own scale
// A box cut by a window keeps its clipped part when at least kKeepFraction of it is inside; a box
// cut more is marked ignore in COCO output (neither rewarded nor penalised) and left out of packed
// training files.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/file_io.h"
#include "detector/detector.h"
#include "eval/metrics/coco_io.h"
#include "eval/tool/cli.h"
#include "eval/tool/packed_dataset.h"

namespace ffd::eval {
namespace {

namespace fs = std::filesystem;
constexpr double kKeepFraction = 0.5;

struct CocoFitArgs {
  std::string in, out, fit = "tiles", format = "packed", size = "320x256";
  bool overwrite = false;
};

// One output image: a window of the input scaled by (sx, sy), placed at (ox, oy) of the output.
struct Window {
  double sx = 1, sy = 1;  // output px per input px
  double ox = 0, oy = 0;  // output px of input (0, 0): negative for crops, positive for padding
};

std::vector<Window> Windows(const std::string& fit, int w, int h, int out_w, int out_h) {
  if (fit == "letterbox") {
    const detector::Letterbox lb = detector::FitLetterbox(w, h, out_w, out_h);
    return {{lb.scale_x(), lb.scale_y(), static_cast<double>(lb.offset_x),
             static_cast<double>(lb.offset_y)}};
  }
  // crop and tiles: cover the output, never shrink (fruit keep their size in pixels).
  const double s = std::max({1.0, static_cast<double>(out_w) / w, static_cast<double>(out_h) / h});
  const int sw = std::max(out_w, static_cast<int>(std::lround(w * s)));
  const int sh = std::max(out_h, static_cast<int>(std::lround(h * s)));
  const double sx = static_cast<double>(sw) / w, sy = static_cast<double>(sh) / h;
  auto starts = [&](int scaled, int out) {
    if (fit == "crop") return std::vector<int>{(scaled - out) / 2};
    const int n = (scaled + out - 1) / out;  // fewest windows that cover
    std::vector<int> v;
    for (int k = 0; k < n; ++k)
      v.push_back(n == 1 ? 0 : static_cast<int>(std::lround(k * (scaled - out) / (n - 1.0))));
    return v;
  };
  std::vector<Window> windows;
  for (int y : starts(sh, out_h)) {
    for (int x : starts(sw, out_w))
      windows.push_back({sx, sy, -static_cast<double>(x), -static_cast<double>(y)});
  }
  return windows;
}

cv::Mat Render(const cv::Mat& bgr, const Window& win, int out_w, int out_h) {
  const int sw = static_cast<int>(std::lround(bgr.cols * win.sx));
  const int sh = static_cast<int>(std::lround(bgr.rows * win.sy));
  cv::Mat scaled = bgr;
  if (sw != bgr.cols || sh != bgr.rows)
    cv::resize(bgr, scaled, cv::Size(sw, sh), 0, 0,
               sw < bgr.cols ? cv::INTER_AREA : cv::INTER_LINEAR);
  cv::Mat out(out_h, out_w, CV_8UC3, cv::Scalar::all(detector::kLetterboxGrey));
  // Intersection of the scaled image (at ox, oy) with the output.
  const int x0 = std::max(0, static_cast<int>(win.ox)), y0 = std::max(0, static_cast<int>(win.oy));
  const int x1 = std::min(out_w, static_cast<int>(win.ox) + sw);
  const int y1 = std::min(out_h, static_cast<int>(win.oy) + sh);
  scaled(cv::Rect(x0 - static_cast<int>(win.ox), y0 - static_cast<int>(win.oy), x1 - x0, y1 - y0))
      .copyTo(out(cv::Rect(x0, y0, x1 - x0, y1 - y0)));
  return out;
}

void RunCocoFit(const CocoFitArgs& args) {
  int out_w = 0, out_h = 0;
  if (std::sscanf(args.size.c_str(), "%dx%d", &out_w, &out_h) != 2 || out_w < 16 || out_h < 16 ||
      out_w > 8192 || out_h > 8192)
    throw std::invalid_argument("coco-fit: --size '" + args.size +
                                "' must be WIDTHxHEIGHT, each in [16, 8192]");
  const fs::path in(args.in);
  const std::string annotations = (in / "annotations.json").string();
  if (!fs::is_regular_file(annotations))
    throw std::invalid_argument("coco-fit: " + annotations + " not found (expected a COCO folder)");
  const CocoGroundTruth gt = ReadCocoGroundTruth(annotations);
  // --overwrite deletes OUT: never the working directory or a folder above it, nor the input.
  const fs::path out = ReplaceableFolder(args.out, "coco-fit");
  if (out == fs::weakly_canonical(fs::absolute(in)).lexically_normal())
    throw std::invalid_argument("coco-fit: --out '" + args.out + "' must differ from the input");
  if (fs::exists(out) && !args.overwrite)
    throw std::invalid_argument("coco-fit: " + out.string() +
                                " exists (pass --overwrite to replace it)");
  if (fs::exists(out) && !fs::is_regular_file(out / "annotations.json"))
    throw std::invalid_argument("coco-fit: refusing to replace " + out.string() +
                                ": it is not a COCO folder (no annotations.json)");
  const fs::path partial = out.string() + ".partial";
  if (fs::exists(partial))
    throw std::invalid_argument("coco-fit: " + partial.string() +
                                " exists (an interrupted run?); remove it first");
  const bool packed = args.format == "packed";
  fs::create_directories(packed ? partial : partial / "images");

  std::map<int64_t, std::vector<const GroundTruthBox*>> boxes_of;
  for (const GroundTruthBox& b : gt.annotations) boxes_of[b.image_id].push_back(&b);
  PackedDatasetWriter writer(out_w, out_h, false);
  nlohmann::json images = nlohmann::json::array(), anns = nlohmann::json::array();
  int64_t next_ann = 1, kept = 0, ignored = 0;
  for (size_t i = 0; i < gt.image_ids.size(); ++i) {
    const std::string path = (in / gt.file_names[i]).string();
    const cv::Mat bgr = gt.file_names[i].empty() ? cv::Mat() : cv::imread(path, cv::IMREAD_COLOR);
    if (bgr.empty())
      throw std::runtime_error("coco-fit: cannot read image '" + path + "' (image id " +
                               std::to_string(gt.image_ids[i]) + " of " + annotations + ")");
    for (const Window& win : Windows(args.fit, bgr.cols, bgr.rows, out_w, out_h)) {
      const int64_t id = static_cast<int64_t>(images.size()) + 1;
      const cv::Mat img = Render(bgr, win, out_w, out_h);
      std::vector<BoxF> packed_boxes;
      for (const GroundTruthBox* b : boxes_of[gt.image_ids[i]]) {
        const Box m{b->bbox.x0 * win.sx + win.ox, b->bbox.y0 * win.sy + win.oy,
                    b->bbox.x1 * win.sx + win.ox, b->bbox.y1 * win.sy + win.oy};
        const Box c{std::clamp(m.x0, 0.0, 1.0 * out_w), std::clamp(m.y0, 0.0, 1.0 * out_h),
                    std::clamp(m.x1, 0.0, 1.0 * out_w), std::clamp(m.y1, 0.0, 1.0 * out_h)};
        if (c.Width() <= 0 || c.Height() <= 0) continue;  // outside this window
        const bool keep = c.Area() >= kKeepFraction * m.Area();
        (keep ? kept : ignored) += 1;
        if (packed && keep) packed_boxes.push_back(c.Cast<float>());
        nlohmann::json a = {{"id", next_ann++},
                            {"image_id", id},
                            {"category_id", b->category_id},
                            {"bbox", {c.x0, c.y0, c.Width(), c.Height()}},
                            {"area", c.Area()},
                            {"iscrowd", b->iscrowd ? 1 : 0}};
        if (!keep || b->ignore) a["ignore"] = 1;
        anns.push_back(std::move(a));
      }
      char name[32];
      std::snprintf(name, sizeof(name), "%06lld.png", static_cast<long long>(id));
      std::string file_name;
      if (packed) {
        cv::Mat rgb;
        cv::cvtColor(img, rgb, cv::COLOR_BGR2RGB);
        writer.AddImage(rgb.data, packed_boxes, std::vector<int>(packed_boxes.size(), 0), nullptr);
        file_name = "data.safetensors#" + std::to_string(id - 1);
      } else {
        file_name = std::string("images/") + name;
        if (!cv::imwrite((partial / file_name).string(), img))
          throw std::runtime_error("coco-fit: cannot write " + (partial / file_name).string());
      }
      images.push_back({{"id", id},
                        {"file_name", file_name},
                        {"width", out_w},
                        {"height", out_h},
                        {"source_file_name", gt.file_names[i]},
                        {"source_image_id", gt.image_ids[i]}});
    }
    std::fprintf(stderr, "\r%zu/%zu images", i + 1, gt.image_ids.size());
  }
  std::fprintf(stderr, "\n");
  nlohmann::json categories = nlohmann::json::array();
  for (const CocoCategory& c : gt.categories)
    categories.push_back({{"id", c.id}, {"name", c.name}});
  const nlohmann::json coco = {{"info",
                                {{"description", "ffdtb coco-fit --fit " + args.fit + " --size " +
                                                     args.size + " of " + args.in},
                                 {"keep_fraction", kKeepFraction}}},
                               {"images", images},
                               {"annotations", anns},
                               {"categories", categories}};
  if (packed) writer.Write((partial / "data.safetensors").string());
  WriteFileAtomic((partial / "annotations.json").string(), coco.dump(1) + "\n");
  if (fs::exists(out)) fs::remove_all(out);
  fs::rename(partial, out);
  std::printf(
      "wrote    %s: %zu images from %zu (%s, %dx%d), %lld boxes kept, %lld cut below %.0f %% "
      "(%s)\n",
      out.c_str(), images.size(), gt.image_ids.size(), args.fit.c_str(), out_w, out_h,
      static_cast<long long>(kept), static_cast<long long>(ignored), 100 * kKeepFraction,
      packed ? "left out of the packed file" : "marked ignore");
}

}  // namespace

void AddCocoFitCommand(CLI::App& app) {
  auto args = std::make_shared<CocoFitArgs>();
  CLI::App* cmd = app.add_subcommand(
      "coco-fit", "Map a COCO folder of any image size to the detector's input (COCO or packed)");
  cmd->add_option("input", args->in, "COCO folder: annotations.json, images by file_name")
      ->required();
  cmd->add_option("--out", args->out, "Output folder (written as OUT.partial, then renamed)")
      ->required();
  cmd->add_option("--fit", args->fit,
                  "letterbox (fit inside, pad), crop (centre window) or tiles (windows covering "
                  "each image: for training)")
      ->capture_default_str()
      ->check(CLI::IsMember({"letterbox", "crop", "tiles"}));
  cmd->add_option("--size", args->size, "Output size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("--format", args->format,
                  "packed (FFD training file data.safetensors) or coco (PNG images)")
      ->capture_default_str()
      ->check(CLI::IsMember({"packed", "coco"}));
  cmd->add_flag("--overwrite", args->overwrite, "Replace an existing output folder");
  cmd->callback([args] { RunCocoFit(*args); });
}

}  // namespace ffd::eval
