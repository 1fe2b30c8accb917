// ffdtb sweep: expand a sweep, run (a shard of) it with local workers, resume after a kill, merge
// into sweep.csv and plots; or write Slurm scripts for a cluster.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "eval/experiment/output_paths.h"
#include "eval/experiment/slurm.h"
#include "eval/experiment/sweep.h"
#include "eval/report/report.h"
#include "eval/tool/cli.h"
#include "eval/tool/cli_progress.h"
#include "eval/tool/detector_sweep.h"
#include "eval/tool/episode_adapter.h"
#include "eval/tool/interrupt.h"

namespace ffd::eval {
namespace {

struct SweepArgs {
  std::string sweep;
  std::string out;  // "" = out/sweeps/<name>
  std::string shard = "0/1";
  int jobs = 1;
  PipelineChoice pipeline;
  bool merge_only = false, no_merge = false, partial = false, no_plots = false;
  bool emit_slurm = false, no_report = false;
  int slurm_shards = 4;
  std::string slurm_time = "02:00:00", slurm_partition;
};

void RunSweepCommand(const SweepArgs& args) {
  namespace fs = std::filesystem;
  const std::string file = ResolveAssetPath(args.sweep);
  const SweepPlan plan = LoadSweep(file);
  const std::string out = args.out.empty() ? SafeJoin("out/sweeps", plan.name) : args.out;
  std::printf("sweep          %s: %zu points x seeds = %zu runs\n", plan.name.c_str(),
              plan.points.size(), plan.runs.size());
  if (plan.DetectorOnly()) {
    std::string labels;
    for (const SweepDetector& d : plan.detectors) labels += (labels.empty() ? "" : ", ") + d.label;
    std::printf("detector-only  %lld images per run (preset %s): %s\n",
                static_cast<long long>(plan.eval_set.views_per_scene), plan.eval_set.preset.c_str(),
                labels.c_str());
  }
  if (args.emit_slurm) {
    SlurmOptions options;
    options.ffdtb = fs::absolute("/proc/self/exe").string();
    std::error_code error;
    const fs::path exe = fs::read_symlink("/proc/self/exe", error);
    if (!error) options.ffdtb = exe.string();
    options.sweep_file = fs::absolute(file).lexically_normal().string();
    options.out_dir = fs::absolute(out).lexically_normal().string();
    options.shards = args.slurm_shards;
    options.jobs = args.jobs;
    options.time_limit = args.slurm_time;
    options.partition = args.slurm_partition;
    options.job_name = "ffdtb-" + plan.name;
    for (const std::string& path : EmitSlurm(options, options.out_dir))
      std::printf("wrote          %s\n", path.c_str());
    return;
  }
  int64_t failed = 0;
  if (!args.merge_only) {
    SweepRunOptions options;
    options.out_dir = out;
    options.shard = ParseShard(args.shard);
    options.jobs = args.jobs;
    options.progress = [&](int64_t done, int64_t total) { PrintProgress(plan.name, done, total); };
    InstallStopHandlers();
    options.stop = StopRequested;
    options.failed = [&](const std::string& id, const nlohmann::json& line) {
      const auto print = [&](const std::string& what, const nlohmann::json& r) {
        if (r.value("status", "ok") != "ok")
          PrintEpisodeFailure(what, id, r.value("status", ""), r.value("message", ""));
      };
      if (line.contains("episode")) print(plan.name, line["episode"]);
      if (line.contains("detectors"))
        for (const auto& [label, r] : line["detectors"].items()) print(plan.name + " " + label, r);
    };
    const SweepRunStats stats =
        plan.DetectorOnly()
            ? RunDetectorSweep(plan, MakeDetectorSetFn(), options)
            : RunSweep(plan, MakeEpisodeFn("", nullptr, args.pipeline.For(args.jobs)), options);
    std::printf("shard %s       %s\n", args.shard.c_str(), DescribeResume(stats, "runs").c_str());
    std::fflush(stdout);
    if (StopRequested())
      throw Interrupted("interrupted: the runs that finished are in " + out +
                        "; run the same command again to resume (merge after)");
    failed = stats.failed;
  }
  const auto check_failed = [&] {
    std::fflush(stdout);
    if (failed > 0)
      throw RunFailed(std::to_string(failed) + " runs of shard " + args.shard +
                      " threw (messages above and in " + out +
                      "); running the shard again retries each once");
  };
  if (args.no_merge) return check_failed();
  const SweepMergeResult merged = MergeSweep(plan, out, args.partial, !args.no_plots);
  std::printf("merged         %lld of %lld runs (%lld duplicates, %lld stale lines left out)\n",
              static_cast<long long>(merged.found), static_cast<long long>(merged.expected),
              static_cast<long long>(merged.duplicates), static_cast<long long>(merged.stale));
  for (const std::string& path : merged.files) std::printf("wrote          %s\n", path.c_str());
  if (!args.no_report) std::printf("wrote          %s\n", report::WriteReport(out).c_str());
  check_failed();
}

}  // namespace

void AddSweepCommand(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand("sweep", "Run a robustness sweep (docs/scenarios.md)");
  cmd->add_option("sweep", args->sweep, "Sweep YAML")->required();
  cmd->add_option("--out", args->out, "Output folder (default out/sweeps/<name>)");
  cmd->add_option("--shard", args->shard, "Run shard i of n (runs with index % n == i)")
      ->capture_default_str();
  cmd->add_option("-j,--jobs", args->jobs, "Parallel local workers")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  cmd->add_flag("--merge-only", args->merge_only, "Only merge existing results");
  AddPipelineOptions(cmd, &args->pipeline);
  cmd->add_flag("--no-merge", args->no_merge, "Only run (a shard); merge later");
  cmd->add_flag("--partial", args->partial, "Merge even when some runs have no results");
  cmd->add_flag("--no-plots", args->no_plots, "Write sweep.csv only");
  cmd->add_flag("--no-report", args->no_report, "Do not write report.html after the merge");
  cmd->add_flag("--emit-slurm", args->emit_slurm,
                "Write Slurm scripts (job array over shards + dependent merge) into --out");
  cmd->add_option("--slurm-shards", args->slurm_shards, "Array tasks for --emit-slurm")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--slurm-time", args->slurm_time, "Time limit per task")->capture_default_str();
  cmd->add_option("--slurm-partition", args->slurm_partition, "Partition (default: the cluster's)");
  cmd->callback([args] { RunSweepCommand(*args); });
}

}  // namespace ffd::eval
