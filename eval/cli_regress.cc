// ffdtb regress: the CI gate. Runs a suite, compares with a baseline, prints what dropped and
// fails (non-zero exit) on a regression; --update rewrites the baseline deliberately.
#include <cstdio>
#include <memory>

#include "eval/cli.h"
#include "eval/cli_progress.h"
#include "eval/coco_io.h"
#include "eval/episode_adapter.h"
#include "eval/output_paths.h"
#include "eval/regress.h"
#include "eval/run_outputs.h"

namespace ffd::eval {
namespace {

struct RegressArgs {
  std::string suite, baseline;
  bool update = false;
  int jobs = 1;
};

void RunRegress(const RegressArgs& args) {
  const Suite suite = LoadSuite(ResolveAssetPath(args.suite));
  const std::string baseline_path = args.baseline.empty()
                                        ? SafeJoin(AssetsDir() + "/baselines", suite.name + ".json")
                                        : args.baseline;
  nlohmann::json baseline;
  if (!args.update) baseline = ReadBaseline(baseline_path);  // fail before running anything
  const auto results = RunSuite(
      suite, MakeEpisodeFn(), args.jobs, [](const std::string& scenario, const EpisodeRecord& r) {
        PrintEpisodeFailure(scenario, EpisodeId(r.seed), r.status, r.message);
      });
  if (args.update) {
    WriteFileAtomic(baseline_path, BaselineJson(suite, results).dump(2) + "\n");
    std::printf("wrote baseline %s\n", baseline_path.c_str());
    return;
  }
  const GateReport report = CompareToBaseline(suite, results, baseline);
  std::fputs(FormatGateReport(report).c_str(), stdout);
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
  cmd->add_option("-j,--jobs", args->jobs, "Parallel episodes")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  cmd->callback([args] { RunRegress(*args); });
}

}  // namespace ffd::eval
