// ffdtb check: validates scenario, sweep or suite files without running anything and prints what
// they resolve to.
#include <cstdio>
#include <memory>

#include "eval/experiment/regress.h"
#include "eval/experiment/scenario.h"
#include "eval/experiment/sweep.h"
#include "eval/tool/cli.h"

namespace ffd::eval {
namespace {

struct CheckArgs {
  std::vector<std::string> files;
  std::string kind = "scenario";
  bool keys = false;
};

void RunCheck(const CheckArgs& args) {
  if (args.keys) {
    std::fputs(ScenarioMarkdownTable().c_str(), stdout);
    return;
  }
  if (args.files.empty()) throw std::runtime_error("check: name at least one file (or --keys)");
  for (const std::string& file : args.files) {
    const std::string path = ResolveAssetPath(file);
    if (args.kind == "sweep") {
      const SweepPlan plan = LoadSweep(path);
      std::printf("%s: ok: sweep '%s', %s, %zu axes, %zu points, %zu runs\n", file.c_str(),
                  plan.name.c_str(), plan.mode.c_str(), plan.axes.size(), plan.points.size(),
                  plan.runs.size());
      for (const SweepAxis& axis : plan.axes)
        std::printf(
            "  axis %s: %s\n", axis.key.c_str(),
            axis.uniform ? "uniform" : (std::to_string(axis.values.size()) + " values").c_str());
    } else if (args.kind == "suite") {
      const Suite suite = LoadSuite(path);
      std::printf("%s: ok: suite '%s', alpha %g, AP margin %g\n", file.c_str(), suite.name.c_str(),
                  suite.alpha, suite.ap_margin);
      for (const ResolvedScenario& s : suite.scenarios)
        std::printf("  %s: %zu episodes (%s)\n", s.name.c_str(), s.seeds.size(), s.source.c_str());
    } else {
      const ResolvedScenario scenario = LoadScenario(path);
      std::printf("# %s: ok\n", file.c_str());
      std::fputs(ResolvedScenarioToYaml(scenario).c_str(), stdout);
    }
  }
  std::fflush(stdout);
}

}  // namespace

void AddCheckCommand(CLI::App& app) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Validate scenario (or sweep, suite) files without running; print the resolved form");
  cmd->add_option("files", args->files, "Scenario YAML files (docs/scenarios.md)");
  cmd->add_option("--kind", args->kind, "What the files are")
      ->capture_default_str()
      ->check(CLI::IsMember({"scenario", "sweep", "suite"}));
  cmd->add_flag("--keys", args->keys, "Print the table of every scenario key (docs/scenarios.md)");
  cmd->callback([args] { RunCheck(*args); });
}

}  // namespace ffd::eval
