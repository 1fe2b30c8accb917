// ffdtb regress: the CI gate. Runs a suite, compares with a baseline, prints what dropped and
// fails (non-zero exit) on a regression; --update rewrites the baseline deliberately.
#include <cstdio>
#include <memory>

#include "eval/cli.h"
#include "eval/coco_io.h"
#include "eval/episode_adapter.h"
#include "eval/output_paths.h"
#include "eval/regress.h"
#include "eval/report/report.h"

namespace ffd::eval {
namespace {

struct RegressArgs {
  std::string suite, baseline;
  std::string out;  // "" = out/gate/<suite name>
  bool update = false, no_report = false;
  int jobs = 1;
};

void RunRegress(const RegressArgs& args) {
  const Suite suite = LoadSuite(ResolveAssetPath(args.suite));
  const std::string baseline_path = args.baseline.empty()
                                        ? SafeJoin(AssetsDir() + "/baselines", suite.name + ".json")
                                        : args.baseline;
  nlohmann::json baseline;
  if (!args.update) baseline = ReadBaseline(baseline_path);  // fail before running anything
  const auto results = RunSuite(suite, MakeEpisodeFn(), args.jobs);
  if (args.update) {
    WriteFileAtomic(baseline_path, BaselineJson(suite, results).dump(2) + "\n");
    std::printf("wrote baseline %s\n", baseline_path.c_str());
    return;
  }
  const GateReport report = CompareToBaseline(suite, results, baseline);
  std::fputs(FormatGateReport(report).c_str(), stdout);
  // The verdict and the report stay in the output folder (CI keeps them), failed or not.
  const std::string out = args.out.empty() ? SafeJoin("out/gate", suite.name) : args.out;
  EnsureDirectory(out);
  const std::string gate_path = SafeJoin(out, "gate.json");
  WriteFileAtomic(gate_path,
                  report::GateJson(suite, baseline_path, baseline, results, report).dump(2) + "\n");
  std::printf("wrote          %s\n", gate_path.c_str());
  if (!args.no_report) std::printf("wrote          %s\n", report::WriteReport(out).c_str());
  std::fflush(stdout);
  if (report.failed) throw std::runtime_error("regression gate failed against " + baseline_path);
}

}  // namespace

void AddRegressCommand(CLI::App& app) {
  auto args = std::make_shared<RegressArgs>();
  CLI::App* cmd = app.add_subcommand("regress", "CI regression gate over a scenario suite");
  cmd->add_option("suite", args->suite, "Suite YAML (assets/scenarios/suites/)")->required();
  cmd->add_option("--baseline", args->baseline,
                  "Baseline JSON (default assets/baselines/<suite name>.json)");
  cmd->add_flag("--update", args->update, "Rewrite the baseline from this run");
  cmd->add_option("--out", args->out,
                  "Folder for gate.json and report.html (default out/gate/<suite>)");
  cmd->add_flag("--no-report", args->no_report, "Do not write report.html");
  cmd->add_option("-j,--jobs", args->jobs, "Parallel episodes")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  cmd->callback([args] { RunRegress(*args); });
}

}  // namespace ffd::eval
