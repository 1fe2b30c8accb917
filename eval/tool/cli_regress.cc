// ffdtb regress: the CI gate. Runs a suite, compares with a baseline, prints what dropped and
// fails (non-zero exit) on a regression; --update rewrites the baseline deliberately.
#include <cstdio>
#include <memory>

#include "common/file_io.h"
#include "eval/experiment/output_paths.h"
#include "eval/experiment/regress.h"
#include "eval/experiment/run_outputs.h"
#include "eval/metrics/coco_io.h"
#include "eval/report/report.h"
#include "eval/tool/cli.h"
#include "eval/tool/cli_progress.h"
#include "eval/tool/dataset_detect.h"
#include "eval/tool/episode_adapter.h"

namespace ffd::eval {
namespace {

struct RegressArgs {
  std::string suite, baseline;
  std::string out;  // "" = out/gate/<suite name>
  bool update = false, no_report = false;
  int jobs = 1;
  PipelineChoice pipeline;
};

// A detector over a dataset folder, scored as `ffdtb eval-detections` scores it by default.
DatasetScore ScoreDataset(const GateDataset& d) {
  const DatasetDetections r =
      DetectDataset(d.folder, {d.detector, d.weights, 0.05f, d.config}, 100, false);
  EvalParams params;
  params.area_buckets = AreaBuckets(ParseSizePreset("paper"));
  params.max_dets = {1, 10, 100};
  const std::vector<SummaryLine> summary = Summarize(EvaluateCoco(r.gt, r.detections, params));
  DatasetScore s;
  s.images = static_cast<int64_t>(r.gt.image_ids.size());
  s.annotations = static_cast<int64_t>(r.gt.annotations.size());
  for (const SummaryLine& line : summary) {
    if (line.key == "AP") s.ap = line.value;
    if (line.key == "AP50") s.ap50 = line.value;
    if (line.key == "AP_S") s.ap_s = line.value;
  }
  std::printf("dataset %-22s %s on %lld images: AP %.3f  AP50 %.3f  AP_S %.3f\n", d.name.c_str(),
              d.detector.c_str(), static_cast<long long>(s.images), s.ap, s.ap50, s.ap_s);
  return s;
}

void RunRegress(const RegressArgs& args) {
  const Suite suite = LoadSuite(ResolveAssetPath(args.suite));
  const std::string baseline_path = args.baseline.empty()
                                        ? SafeJoin(AssetsDir() + "/baselines", suite.name + ".json")
                                        : args.baseline;
  nlohmann::json baseline;
  if (!args.update) baseline = ReadBaseline(baseline_path);  // fail before running anything
  const auto results =
      RunSuite(suite, MakeEpisodeFn("", nullptr, args.pipeline.For(args.jobs)), args.jobs,
               [](const std::string& scenario, const EpisodeRecord& r) {
                 PrintEpisodeFailure(scenario, EpisodeId(r.seed), r.status, r.message);
               });
  const DatasetScores datasets = ScoreDatasets(suite.datasets, ScoreDataset);
  if (args.update) {
    nlohmann::json out = BaselineJson(suite, results);
    out["datasets"] = DatasetScoresJson(datasets);
    WriteFileAtomic(baseline_path, out.dump(2) + "\n");
    std::printf("wrote baseline %s\n", baseline_path.c_str());
    return;
  }
  GateReport report = CompareToBaseline(suite, results, baseline);
  CompareDatasets(datasets, baseline, suite.ap_margin, &report);
  std::fputs(FormatGateReport(report).c_str(), stdout);
  // The verdict and the report stay in the output folder (CI keeps them), failed or not.
  const std::string out = args.out.empty() ? SafeJoin("out/gate", suite.name) : args.out;
  EnsureDirectory(out);
  const std::string gate_path = SafeJoin(out, "gate.json");
  WriteFileAtomic(
      gate_path,
      report::GateJson(suite, baseline_path, baseline, results, datasets, report).dump(2) + "\n");
  std::printf("wrote          %s\n", gate_path.c_str());
  if (!args.no_report) std::printf("wrote          %s\n", report::WriteReport(out).c_str());
  std::fflush(stdout);
  if (report.failed) throw RunFailed("regression gate failed against " + baseline_path);
}

}  // namespace

void AddRegressCommand(CLI::App& app) {
  auto args = std::make_shared<RegressArgs>();
  CLI::App* cmd = app.add_subcommand("regress", "CI regression gate over a scenario suite");
  cmd->add_option("suite", args->suite, "Suite YAML (assets/scenarios/suites/)")->required();
  cmd->add_option("--baseline", args->baseline,
                  "Baseline JSON (default assets/baselines/<suite name>.json)");
  cmd->add_flag("--update", args->update, "Rewrite the baseline from this run");
  AddPipelineOptions(cmd, &args->pipeline);
  cmd->add_option("--out", args->out,
                  "Folder for gate.json and report.html (default out/gate/<suite>)");
  cmd->add_flag("--no-report", args->no_report, "Do not write report.html");
  cmd->add_option("-j,--jobs", args->jobs, "Parallel episodes")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  cmd->callback([args] { RunRegress(*args); });
}

}  // namespace ffd::eval
