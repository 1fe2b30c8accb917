// ffdtb bench metrics: the COCO-style evaluator on synthetic, seeded dense scenes (many fruit per
// image), timing per-image evaluation (AddFrame) and accumulation (Evaluate) separately.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <stdexcept>

#include "common/file_io.h"
#include "common/machine_info.h"
#include "eval/metrics/coco_evaluator.h"
#include "eval/metrics/coco_io.h"
#include "eval/metrics/coco_summary.h"
#include "eval/tool/cli.h"

namespace ffd::eval {
namespace {

using Clock = std::chrono::steady_clock;

double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct MetricsBenchArgs {
  int images = 10000;
  int gt_per_image = 50;
  int dets_per_image = 300;
  int categories = 1;
  int max_dets = 100;
  std::string sizes = "paper";
  unsigned seed = 1;
  std::string write_coco;  // folder for gt.json + detections.json; also times the file path
};

// Coordinates on a 1/64 px grid: x + w and (x + w) - x are exact, so boxes survive the trip
// through COCO's x y w h bit for bit and the file path can be compared with the streaming one.
double Grid(double v) { return std::round(v * 64.0) / 64.0; }
Box GridBox(double x0, double y0, double x1, double y1) {
  return {Grid(x0), Grid(y0), Grid(std::max(x0, x1)), Grid(std::max(y0, y1))};
}

// Writes the synthetic frames as COCO ground truth (with the "area" COCOeval needs: the box area)
// and a COCO results list, streaming (3M detections need no DOM), through atomic files committed
// at the end.
class CocoWriter {
 public:
  explicit CocoWriter(const std::string& dir)
      : gt_path_(InFolder(dir, "gt.json")),
        dt_path_(InFolder(dir, "detections.json")),
        gt_file_(gt_path_),
        dt_file_(dt_path_) {
    gt_ << "{\"annotations\": [";
    dt_ << "[";
  }
  void Add(const std::vector<GroundTruthBox>& gt, const std::vector<Detection>& dt) {
    char line[512];
    for (const auto& g : gt) {
      std::snprintf(
          line, sizeof(line),
          "%s\n{\"id\": %lld, \"image_id\": %lld, \"category_id\": %lld, \"bbox\": [%.17g, "
          "%.17g, %.17g, %.17g], \"area\": %.17g, \"iscrowd\": %d, \"visible_fraction\": %.17g, "
          "\"distance_m\": %.17g}",
          gt_count_++ ? "," : "", static_cast<long long>(g.id), static_cast<long long>(g.image_id),
          static_cast<long long>(g.category_id), g.bbox.x0, g.bbox.y0, g.bbox.Width(),
          g.bbox.Height(), g.bbox.Area(), g.iscrowd ? 1 : 0, g.visible_fraction.value_or(0),
          g.distance_m.value_or(0));
      gt_ << line;
    }
    for (const auto& d : dt) {
      std::snprintf(line, sizeof(line),
                    "%s\n{\"image_id\": %lld, \"category_id\": %lld, \"bbox\": [%.17g, %.17g, "
                    "%.17g, %.17g], \"score\": %.17g}",
                    dt_count_++ ? "," : "", static_cast<long long>(d.image_id),
                    static_cast<long long>(d.category_id), d.bbox.x0, d.bbox.y0, d.bbox.Width(),
                    d.bbox.Height(), d.score);
      dt_ << line;
    }
  }
  void Finish(int images, int categories) {
    gt_ << "],\n\"images\": [";
    for (int i = 1; i <= images; ++i) gt_ << (i > 1 ? ", " : "") << "{\"id\": " << i << "}";
    gt_ << "],\n\"categories\": [";
    for (int c = 1; c <= categories; ++c) {
      gt_ << (c > 1 ? ", " : "") << "{\"id\": " << c << ", \"name\": \"fruit" << c << "\"}";
    }
    gt_ << "]}\n";
    dt_ << "]\n";
    gt_file_.Commit();
    dt_file_.Commit();
  }
  const std::string& gt_path() const { return gt_path_; }
  const std::string& dt_path() const { return dt_path_; }

 private:
  // dir/name, creating dir.
  static std::string InFolder(const std::string& dir, const char* name) {
    std::filesystem::create_directories(dir);
    return (std::filesystem::path(dir) / name).string();
  }

  std::string gt_path_, dt_path_;
  AtomicFile gt_file_, dt_file_;
  std::ostream& gt_ = gt_file_.stream();
  std::ostream& dt_ = dt_file_.stream();
  int64_t gt_count_ = 0, dt_count_ = 0;
};

// One synthetic image: fruit of log-uniform size (4 to 120 px) in a 1280 x 960 frame with random
// visibility and distance, one crowd region, and detections that are jittered copies of most fruit
// plus random clutter, scores higher for the copies.
void MakeImage(const MetricsBenchArgs& args, int64_t image_id, std::mt19937& rng,
               std::vector<GroundTruthBox>* gt, std::vector<Detection>* dt) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> category(1, args.categories);
  auto random_box = [&](double side) {
    const double aspect = 0.8 + 0.45 * unit(rng);
    const double w = side * aspect, h = side / aspect;
    const double x = unit(rng) * (1280 - w), y = unit(rng) * (960 - h);
    return GridBox(x, y, x + w, y + h);
  };
  gt->clear();
  dt->clear();
  for (int i = 0; i < args.gt_per_image; ++i) {
    GroundTruthBox g;
    g.id = image_id * args.gt_per_image + i + 1;
    g.image_id = image_id;
    g.category_id = category(rng);
    g.bbox = random_box(4.0 * std::pow(30.0, unit(rng)));
    g.iscrowd = i == 0;
    g.visible_fraction = unit(rng);
    g.distance_m = 0.3 + 5.7 * unit(rng);
    gt->push_back(g);
  }
  std::normal_distribution<double> jitter(0.0, 0.08);
  for (const auto& g : *gt) {
    const int copies = unit(rng) < 0.85 ? 1 + static_cast<int>(unit(rng) * 3) : 0;
    for (int c = 0; c < copies && static_cast<int>(dt->size()) < args.dets_per_image; ++c) {
      const double w = g.bbox.Width(), h = g.bbox.Height();
      const double x0 = g.bbox.x0 + w * jitter(rng), y0 = g.bbox.y0 + h * jitter(rng);
      const double x1 = g.bbox.x1 + w * jitter(rng), y1 = g.bbox.y1 + h * jitter(rng);
      dt->push_back({image_id, unit(rng) < 0.9 ? g.category_id : category(rng),
                     GridBox(x0, y0, x1, y1), 0.3 + 0.7 * unit(rng)});
    }
  }
  while (static_cast<int>(dt->size()) < args.dets_per_image) {
    dt->push_back(
        {image_id, category(rng), random_box(4.0 * std::pow(30.0, unit(rng))), 0.6 * unit(rng)});
  }
}

void RunMetricsBench(const MetricsBenchArgs& args) {
  EvalParams params;
  params.area_buckets = AreaBuckets(ParseSizePreset(args.sizes));
  params.max_dets = {1, 10, args.max_dets};
  Evaluator evaluator(params);
  std::printf("machine  %s\n", Describe(ToolMachine()).c_str());
  std::printf(
      "data     %d images x %d ground truth x %d detections, %d categories, seed %u "
      "(std::mt19937)\n",
      args.images, args.gt_per_image, args.dets_per_image, args.categories, args.seed);
  std::printf(
      "params   %zu IoU thresholds, %zu recall points, maxDets {1, 10, %d}, %zu buckets (%s sizes, "
      "visible fraction, distance)\n",
      params.iou_thresholds.size(), params.recall_thresholds.size(), args.max_dets,
      params.AllBuckets().size(), args.sizes.c_str());

  std::mt19937 rng(args.seed);
  std::vector<GroundTruthBox> gt;
  std::vector<Detection> dt;
  // Wall time and this process's CPU time: on a shared machine the CPU time is the stable figure.
  double add_seconds = 0, add_cpu = 0;
  std::unique_ptr<CocoWriter> writer;
  if (!args.write_coco.empty()) writer = std::make_unique<CocoWriter>(args.write_coco);
  for (int i = 0; i < args.images; ++i) {
    MakeImage(args, i + 1, rng, &gt, &dt);
    if (writer) writer->Add(gt, dt);
    const auto t0 = Clock::now();
    const double c0 = CpuSeconds();
    evaluator.AddFrame(i + 1, gt, dt);
    add_cpu += CpuSeconds() - c0;
    add_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
  }
  const auto t0 = Clock::now();
  const double c0 = CpuSeconds();
  const EvalResult result = evaluator.Evaluate();
  const double evaluate_cpu = CpuSeconds() - c0;
  const double evaluate_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto summary = Summarize(result);

  std::printf("AddFrame %7.3f s wall %7.3f s CPU  (per-image matching, all images)\n", add_seconds,
              add_cpu);
  std::printf("Evaluate %7.3f s wall %7.3f s CPU  (accumulate: sort, precision/recall)\n",
              evaluate_seconds, evaluate_cpu);
  std::printf(
      "total    %7.3f s wall %7.3f s CPU  accumulate+evaluate, one thread (data generation "
      "excluded)\n",
      add_seconds + evaluate_seconds, add_cpu + evaluate_cpu);
  if (writer) {
    writer->Finish(args.images, args.categories);
    const auto f0 = Clock::now();
    const double fc0 = CpuSeconds();
    const CocoGroundTruth coco_gt = ReadCocoGroundTruth(writer->gt_path());
    const std::vector<Detection> coco_dt = ReadCocoDetections(writer->dt_path(), coco_gt);
    const double read_cpu = CpuSeconds() - fc0;
    const double read_seconds = std::chrono::duration<double>(Clock::now() - f0).count();
    const auto e0 = Clock::now();
    const double ec0 = CpuSeconds();
    const EvalResult from_files = EvaluateCoco(coco_gt, coco_dt, params);
    const double file_eval_cpu = CpuSeconds() - ec0;
    const double file_eval_seconds = std::chrono::duration<double>(Clock::now() - e0).count();
    const bool identical =
        from_files.precision == result.precision && from_files.recall == result.recall;
    std::printf("files    %s, %s\n", writer->gt_path().c_str(), writer->dt_path().c_str());
    std::printf("read     %7.3f s wall %7.3f s CPU  (parse both JSON files)\n", read_seconds,
                read_cpu);
    std::printf("evaluate %7.3f s wall %7.3f s CPU  (file path: grouping, AddFrame, Evaluate)\n",
                file_eval_seconds, file_eval_cpu);
    std::printf("file path vs streaming: %s\n",
                identical ? "identical precision and recall arrays" : "DIFFERENT (a bug)");
    if (!identical) throw std::runtime_error("file and streaming evaluations differ");
  }
  std::printf("summary  AP %.3f  AP50 %.3f  AP75 %.3f  AR%d %.3f\n", summary[0].value,
              summary[1].value, summary[2].value, args.max_dets, summary[8].value);
}

}  // namespace

void AddMetricsBench(CLI::App& bench) {
  auto args = std::make_shared<MetricsBenchArgs>();
  CLI::App* cmd = bench.add_subcommand(
      "metrics", "Seconds to evaluate COCO-style AP on synthetic dense images");
  cmd->add_option("--images", args->images, "Images")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000000));
  cmd->add_option("--gt-per-image", args->gt_per_image, "Ground-truth boxes per image")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  cmd->add_option("--dets-per-image", args->dets_per_image, "Detections per image")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--categories", args->categories, "Categories")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--max-dets", args->max_dets, "Largest maxDets ({1, 10, N})")
      ->capture_default_str()
      ->check(CLI::Range(11, 1000000));
  cmd->add_option("--sizes", args->sizes, "Size buckets: paper or coco")
      ->capture_default_str()
      ->check(CLI::IsMember({"paper", "coco"}));
  cmd->add_option("--seed", args->seed, "Seed of the synthetic data")->capture_default_str();
  cmd->add_option(
      "--write-coco", args->write_coco,
      "Also write the data as DIR/gt.json + DIR/detections.json (COCO), time reading and "
      "evaluating them, and check the file path gives the streaming result");
  cmd->callback([args] { RunMetricsBench(*args); });
}

}  // namespace ffd::eval
