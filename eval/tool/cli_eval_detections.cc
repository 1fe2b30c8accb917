// ffdtb eval-detections: COCO ground truth + COCO results list -> COCOeval's 12-line summary, the
// testbed's breakdowns, a results JSON and precision-recall curves.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "common/file_io.h"
#include "eval/metrics/coco_io.h"
#include "eval/metrics/coco_summary.h"
#include "eval/metrics/duplicate_rate.h"
#include "eval/metrics/pr_curves.h"
#include "eval/tool/cli.h"

namespace ffd::eval {
namespace {

struct EvalDetectionsArgs {
  std::string gt_path, dt_path;
  std::string sizes = "paper";
  int max_dets = 100;
  bool pycocotools_headline = false;
  bool pycocotools_ignore = false;
  std::string out, pr_dir;
};

void PrintBreakdown(const std::string& title, const std::vector<BinScore>& bins) {
  if (bins.empty()) return;
  int64_t total = 0;
  for (const auto& bin : bins) total += bin.num_gt;
  if (total == 0) {
    std::printf("%s: no ground truth carries the attribute\n", title.c_str());
    return;
  }
  std::printf("%s:\n", title.c_str());
  for (const auto& bin : bins) {
    std::printf("  %-22s gt %8lld   AP %6.3f   AP50 %6.3f   AR %6.3f\n", bin.interval.c_str(),
                static_cast<long long>(bin.num_gt), bin.ap, bin.ap50, bin.ar);
  }
}

void RunEvalDetections(const EvalDetectionsArgs& args) {
  EvalParams params;
  params.area_buckets = AreaBuckets(ParseSizePreset(args.sizes));
  params.max_dets = {1, 10, args.max_dets};
  params.headline_max_dets_100 = args.pycocotools_headline;
  params.honour_ignore_flag = !args.pycocotools_ignore;
  params.Validate();  // before reading large files

  const CocoGroundTruth gt = ReadCocoGroundTruth(args.gt_path);
  int64_t unknown_category = 0;
  const std::vector<Detection> detections = ReadCocoDetections(args.dt_path, gt, &unknown_category);
  const EvalResult result = EvaluateCoco(gt, detections, params);
  const std::vector<SummaryLine> summary = Summarize(result);

  // Render every output before writing any, so bad input or a failed render leaves nothing behind.
  const std::string json_text =
      args.out.empty() ? "" : ResultToJson(result, summary, gt.categories).dump(2) + "\n";
  const auto pr_files = args.pr_dir.empty() ? std::vector<std::pair<std::string, std::string>>{}
                                            : RenderPrCurves(result, gt.categories, args.pr_dir);

  std::printf("ground truth  %s: %zu images, %zu annotations, %zu categories\n",
              args.gt_path.c_str(), gt.image_ids.size(), gt.annotations.size(),
              gt.categories.size());
  std::printf("detections    %s: %zu\n", args.dt_path.c_str(), detections.size());
  if (unknown_category > 0) {
    std::printf(
        "note          %lld detections with a category not in the ground truth were ignored (as "
        "COCOeval does)\n",
        static_cast<long long>(unknown_category));
  }
  std::printf("sizes %s (small %s, medium %s, large %s), maxDets {1, 10, %d}%s\n",
              args.sizes.c_str(), params.area_buckets[1].IntervalString().c_str(),
              params.area_buckets[2].IntervalString().c_str(),
              params.area_buckets[3].IntervalString().c_str(), args.max_dets,
              args.pycocotools_headline ? ", headline AP at maxDets=100 (pycocotools)" : "");
  std::fputs(FormatSummary(result, summary).c_str(), stdout);
  for (const double min_score : {0.3, 0.5}) {
    const DuplicateCount dup = CountDuplicates(gt, detections, min_score);
    std::printf(
        "duplicates    %lld of %lld detections with score >= %.1f (%.1f %%) box a fruit "
        "already boxed by a higher score (IoU >= 0.5)\n",
        static_cast<long long>(dup.duplicates), static_cast<long long>(dup.detections), min_score,
        100 * dup.Rate());
  }
  const std::string at = " (maxDets=" + std::to_string(args.max_dets) + ")";
  PrintBreakdown("AP by visible fraction" + at,
                 Breakdown(result, BucketAttribute::kVisibleFraction));
  PrintBreakdown("AP by distance in m" + at, Breakdown(result, BucketAttribute::kDistance));

  if (!args.pr_dir.empty()) {
    std::error_code error;
    std::filesystem::create_directories(args.pr_dir, error);
    if (error)
      throw std::runtime_error(args.pr_dir + ": cannot create directory: " + error.message());
  }
  if (!args.out.empty()) {
    WriteFileAtomic(args.out, json_text);
    std::printf("wrote         %s\n", args.out.c_str());
  }
  for (const auto& [path, bytes] : pr_files) WriteFileAtomic(path, bytes);
  if (!args.pr_dir.empty())
    std::printf("wrote         %zu files in %s\n", pr_files.size(), args.pr_dir.c_str());
  std::fflush(stdout);
}

}  // namespace

void AddEvalDetectionsCommand(CLI::App& app) {
  auto args = std::make_shared<EvalDetectionsArgs>();
  CLI::App* cmd = app.add_subcommand("eval-detections",
                                     "COCO-style box AP (exactly as pycocotools' COCOeval) of a "
                                     "COCO results list against COCO ground truth");
  cmd->add_option("--gt", args->gt_path, "COCO ground-truth JSON (images, annotations, categories)")
      ->required();
  cmd->add_option("--dt", args->dt_path,
                  "COCO results JSON: [{image_id, category_id, bbox [x,y,w,h], score}]")
      ->required();
  cmd->add_option("--sizes", args->sizes, "Size buckets: paper (10^2 / 30^2) or coco (32^2 / 96^2)")
      ->capture_default_str()
      ->check(CLI::IsMember({"paper", "coco"}));
  cmd->add_option("--max-dets", args->max_dets,
                  "Largest maxDets (the list is {1, 10, N}); the summary uses it")
      ->capture_default_str()
      ->check(CLI::Range(11, 1000000));
  cmd->add_flag(
      "--pycocotools-headline", args->pycocotools_headline,
      "First line at maxDets=100 as COCOeval hard-codes it (-1 when 100 is not in the list)");
  cmd->add_flag(
      "--pycocotools-ignore", args->pycocotools_ignore,
      "Disregard annotations' \"ignore\" field as COCOeval does (only iscrowd is ignored)");
  cmd->add_option("--out", args->out,
                  "Write the results (summary, per category, breakdowns, params) as JSON");
  cmd->add_option("--pr-curves", args->pr_dir,
                  "Write precision-recall curves (CSV and PNG) into this folder");
  cmd->callback([args] { RunEvalDetections(*args); });
}

}  // namespace ffd::eval
