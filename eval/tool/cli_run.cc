// ffdtb run: one scenario headless; resumable; writes the run's files
// (eval/experiment/run_outputs.h) and prints a short summary table.
#include <cstdio>
#include <memory>

#include "eval/experiment/episode_summary.h"
#include "eval/experiment/output_paths.h"
#include "eval/experiment/run_outputs.h"
#include "eval/experiment/scenario.h"
#include "eval/report/report.h"
#include "eval/tool/cli.h"
#include "eval/tool/cli_progress.h"
#include "eval/tool/episode_adapter.h"
#include "eval/tool/interrupt.h"

namespace ffd::eval {
namespace {

struct RunArgs {
  std::string scenario = "assets/scenarios/farm_pick.yaml";
  std::string out = "out/runs";
  int jobs = 1;
  bool no_report = false;
  PipelineChoice pipeline;
};

void RunRun(const RunArgs& args) {
  const ResolvedScenario scenario = LoadScenario(ResolveAssetPath(args.scenario));
  RunOptions options;
  options.out_dir = SafeJoin(args.out, scenario.name);
  const FolderLock lock(options.out_dir);
  InstallStopHandlers();
  options.stop = StopRequested;
  EpisodeProgressBar bar(scenario.name, static_cast<int64_t>(scenario.seeds.size()),
                         scenario.scenario.task.time_limit);
  const EpisodeFn run_episode = MakeEpisodeFn(
      options.out_dir, [&](uint64_t seed, double sim_time) { bar.Running(seed, sim_time); },
      args.pipeline.For(args.jobs));
  const EpisodeFn fn = [&](const ResolvedScenario& s, uint64_t seed) {
    struct Finish {  // also when the episode throws (RunScenario records it as an exception)
      EpisodeProgressBar& bar;
      uint64_t seed;
      ~Finish() { bar.Finished(seed); }
    } finish{bar, seed};
    return run_episode(s, seed);
  };
  options.jobs = args.jobs;
  options.progress = [&](int64_t done, int64_t) { bar.Done(done); };
  options.failed = [&](const std::string& id, const EpisodeRecord& r) {
    PrintEpisodeFailure(scenario.name, id, r.status, r.message);
  };
  ResumeStats stats;
  const std::vector<EpisodeRecord> episodes = RunScenario(scenario, fn, options, &stats);
  std::printf("episodes       %s\n", DescribeResume(stats).c_str());
  lock.CheckHeld();
  for (const std::string& path : WriteRunOutputs(options.out_dir, scenario, episodes))
    std::printf("wrote          %s\n", path.c_str());
  const RecordSection& record = scenario.scenario.record;
  if (record.video || record.sample_frames > 0) {
    std::printf("wrote          %s/episode_<seed>/ (%s%s%s)\n", options.out_dir.c_str(),
                record.video ? "episode.mp4, snapshots/" : "",
                record.video && record.sample_frames > 0 ? ", " : "",
                record.sample_frames > 0 ? "sample_*.png" : "");
  }
  if (!args.no_report)
    std::printf("wrote          %s\n", report::WriteReport(options.out_dir).c_str());
  std::fputs(FormatSummaryTable(Aggregate(episodes)).c_str(), stdout);
  std::fflush(stdout);
  if (StopRequested())
    throw Interrupted("interrupted: the files above hold the " + std::to_string(episodes.size()) +
                      " of " + std::to_string(scenario.seeds.size()) +
                      " episodes that finished; run the same command again to resume");
  if (stats.failed > 0) {
    std::string ids;
    for (const EpisodeRecord& r : episodes)
      if (EpisodeFailed(r)) ids += (ids.empty() ? "" : ", ") + EpisodeId(r.seed);
    throw RunFailed(std::to_string(stats.failed) + " of " + std::to_string(episodes.size()) +
                    " episodes threw (" + ids + "; messages above and in " + options.out_dir +
                    "/episodes.jsonl); running again retries each once");
  }
}

}  // namespace

void AddRunCommand(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "Run a scenario's episodes headless (resumable)");
  cmd->add_option("scenario", args->scenario,
                  "Scenario YAML (docs/scenarios.md); the default picks fruit in the farm with the "
                  "shipped FFD weights")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Output folder; the run writes OUT/<scenario name>/")
      ->capture_default_str();
  cmd->add_option("-j,--jobs", args->jobs, "Parallel episodes (one simulation state each)")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  cmd->add_flag("--no-report", args->no_report, "Do not write OUT/<name>/report.html");
  AddPipelineOptions(cmd, &args->pipeline);
  cmd->callback([args] { RunRun(*args); });
}

}  // namespace ffd::eval
