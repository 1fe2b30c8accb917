// ffdtb report: report.html of a run, sweep or gate folder; ffdtb sensitivity: which of a sweep's
// conditions predict grasp failure; ffdtb why: the chain of events behind each failed attempt.
#include <cstdio>
#include <memory>
#include <optional>

#include "common/file_io.h"
#include "eval/experiment/output_paths.h"
#include "eval/report/failure_chain.h"
#include "eval/report/report.h"
#include "eval/tool/cli.h"

namespace ffd::eval {
namespace {

struct ReportArgs {
  std::string dir;
  bool no_frames = false;
};

struct SensitivityArgs {
  std::string dir;
  int bootstrap = 200;
  int top = 3;
  uint64_t seed = 1;
};

nlohmann::json SensitivityJson(const report::SensitivityResult& r) {
  nlohmann::json ranked = nlohmann::json::array();
  for (const report::ConditionEffect& e : r.ranked)
    ranked.push_back({{"condition", e.name},
                      {"log_odds_per_sd", e.coefficient},
                      {"ci95", {e.lo, e.hi}},
                      {"significant", e.Significant()},
                      {"swing", e.swing},
                      {"mean", e.mean},
                      {"sd", e.sd},
                      {"min", e.min},
                      {"max", e.max}});
  nlohmann::json dependence = nlohmann::json::array();
  for (const report::PartialDependence& pd : r.dependence)
    dependence.push_back({{"condition", pd.name},
                          {"x", pd.x},
                          {"success", pd.y},
                          {"lo", pd.lo},
                          {"hi", pd.hi},
                          {"observed",
                           {{"x", pd.bin_x},
                            {"rate", pd.bin_rate},
                            {"lo", pd.bin_lo},
                            {"hi", pd.bin_hi},
                            {"attempts", pd.bin_attempts}}}});
  return {{"method",
           "binomial logistic regression on standardised conditions, ridge 0.1; 95 % percentile "
           "bootstrap over episodes"},
          {"episodes", r.episodes},
          {"attempts", r.attempts},
          {"successes", r.successes},
          {"bootstrap", r.bootstrap},
          {"ranked", ranked},
          {"partial_dependence", dependence},
          {"not_fitted", r.dropped}};
}

}  // namespace

void AddReportCommand(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "report", "Write OUT/report.html for a run, sweep or gate folder (self-contained)");
  cmd->add_option("dir", args->dir, "Output folder of ffdtb run, sweep or regress")->required();
  cmd->add_flag("--no-frames", args->no_frames,
                "Leave video frames out of the failure gallery (no ffmpeg calls)");
  cmd->callback([args] {
    report::ReportOptions options;
    options.failure_frames = !args->no_frames;
    std::printf("wrote          %s\n", report::WriteReport(args->dir, options).c_str());
  });
}

void AddWhyCommand(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  auto seed = std::make_shared<std::optional<uint64_t>>();
  CLI::App* cmd = app.add_subcommand(
      "why", "Print the chain of events behind each failed attempt of a run (docs/scenarios.md)");
  cmd->add_option("dir", *dir, "Output folder of ffdtb run")->required();
  cmd->add_option("--seed", *seed, "Only this episode's attempts");
  cmd->callback(
      [dir, seed] { std::fputs(report::FailureChainsText(*dir, *seed).c_str(), stdout); });
}

void AddSensitivityCommand(CLI::App& app) {
  auto args = std::make_shared<SensitivityArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sensitivity", "Which of a sweep's conditions predict grasp failure (docs/scenarios.md)");
  cmd->add_option("dir", args->dir, "Output folder of an ffdtb sweep (random sampling is best)")
      ->required();
  cmd->add_option("--bootstrap", args->bootstrap, "Bootstrap resamples of episodes")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--top", args->top, "Partial-dependence curves for this many conditions")
      ->capture_default_str()
      ->check(CLI::Range(0, 100));
  cmd->add_option("--seed", args->seed, "Seed of the bootstrap")->capture_default_str();
  cmd->callback([args] {
    if (report::DetectOutputKind(args->dir) != report::OutputKind::kSweep)
      throw std::runtime_error(args->dir + ": not a sweep folder (no results-*.jsonl)");
    report::SensitivityOptions options;
    options.bootstrap = args->bootstrap;
    options.top = args->top;
    options.seed = args->seed;
    const report::SensitivityResult r =
        report::AnalyseSensitivity(report::SweepSensitivityInput(args->dir), options);
    std::fputs(report::FormatSensitivity(r).c_str(), stdout);
    const std::string json_path = SafeJoin(args->dir, "sensitivity.json");
    WriteFileAtomic(json_path, SensitivityJson(r).dump(2) + "\n");
    std::printf("wrote          %s\n", json_path.c_str());
    std::printf("wrote          %s\n", report::WriteReport(args->dir).c_str());
  });
}

}  // namespace ffd::eval
