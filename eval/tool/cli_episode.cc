// ffdtb episode: runs grasp episodes (scene + detector + controller in MuJoCo) for one or more
// seeds, prints each attempt and the real-time factor of every stage, and a total over the seeds.
#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/machine_info.h"
#include "controller/outcome.h"
#include "eval/runner/episode.h"
#include "eval/tool/cli.h"

namespace ffd::eval {
namespace {

struct EpisodeArgs {
  EpisodeConfig config;
  std::vector<std::uint64_t> seeds = {0};
  bool quiet = false;
  bool ideal_sensing = false;
  PipelineChoice pipeline;
};

void PrintEpisode(const EpisodeResult& r) {
  std::printf("%-7s %-16s %5s %7s %5s %6s %6s %7s %8s %8s\n", "attempt", "outcome", "fruit",
              "err_mm", "stem", "picked", "in_bin", "success", "start_s", "end_s");
  for (const AttemptRecord& a : r.attempts) {
    std::printf("%-7d %-16s %5d %7.1f %5s %6s %6s %7s %8.2f %8.2f\n", a.index,
                controller::OutcomeName(a.outcome), a.fruit, 1000 * a.target_error,
                a.stem_released ? "yes" : "no", a.picked ? "yes" : "no", a.in_bin ? "yes" : "no",
                a.success ? "YES" : "no", a.start_time, a.end_time);
  }
  std::printf(
      "%s seed %llu: %zu attempts, %d successes (truth), %d picked; end %s; %.1f s "
      "simulated in %.1f s (real-time factor %.2f; setup %.1f s)\n",
      r.scene.c_str(), static_cast<unsigned long long>(r.seed), r.attempts.size(), r.successes,
      r.picked, EpisodeEndName(r.end), r.sim_time, r.wall_time, r.RealTimeFactor(r.wall_time),
      r.setup_time);
  std::printf("%-8s %9s %10s %12s\n", "stage", "wall_s", "share", "real-time x");
  for (const auto& [name, seconds] : r.stages.Named()) {
    std::printf("%-8s %9.2f %9.1f%% %12.2f\n", name, seconds,
                r.wall_time > 0 ? 100 * seconds / r.wall_time : 0.0, r.RealTimeFactor(seconds));
  }
  std::printf(
      "frames %d (%.1f Hz), physics steps %ld, detector %s latency mean %.2f ms, max "
      "%.2f ms; health: %d unstable, %d bad state, %d contact overflow\n",
      r.frames, r.sim_time > 0 ? r.frames / r.sim_time : 0.0, r.physics_steps, r.detector.c_str(),
      r.detector_latency_ms, r.detector_latency_max_ms, r.health.unstable_steps,
      r.health.bad_state_steps, r.health.contact_overflow);
  std::printf(
      "sensing: detections reach the controller %.1f ms after capture; %d frames dropped "
      "(detector busy)\n",
      r.detection_delay_ms, r.frames_dropped);
  for (const std::string& v : r.attachment_violations) std::printf("ATTACHMENT: %s\n", v.c_str());
}

void RunEpisodes(const EpisodeArgs& args) {
  const bool tty = isatty(STDERR_FILENO);
  std::cout << "machine  " << Describe(ToolMachine()) << "\n";
  int attempts = 0, successes = 0, picked = 0;
  double sim = 0, wall = 0;
  std::map<std::string, int> outcomes;
  for (const std::uint64_t seed : args.seeds) {
    EpisodeConfig config = args.config;
    config.seed = seed;
    config.pipelined_detection = args.pipeline.For(1);  // one episode at a time
    if (!config.out_dir.empty() && args.seeds.size() > 1) {
      const std::string stem = std::filesystem::path(config.scene).stem().string();
      config.out_dir =
          (std::filesystem::path(config.out_dir) / (stem + "_seed" + std::to_string(seed)))
              .string();
    }
    EpisodeCallbacks callbacks;
    if (!args.quiet) {
      callbacks.progress = [&](const EpisodeProgress& p) {
        std::fprintf(stderr,
                     "%s%s seed %llu  t %6.1f / %.0f s  frames %5d  attempts %d (%d ok)  "
                     "%-9s  %.2fx real time%s",
                     tty ? "\r" : "", config.scene.c_str(), static_cast<unsigned long long>(seed),
                     p.sim_time, config.time_limit, p.frames, p.attempts, p.successes_so_far,
                     p.phase.c_str(), p.wall_time > 0 ? p.sim_time / p.wall_time : 0.0,
                     tty ? "" : "\n");
      };
    }
    const EpisodeResult r = RunEpisode(config, &callbacks);
    if (!args.quiet && tty) std::fprintf(stderr, "\n");
    PrintEpisode(r);
    if (!config.out_dir.empty()) std::cout << "wrote    " << config.out_dir << "\n";
    std::cout << std::flush;
    attempts += static_cast<int>(r.attempts.size());
    successes += r.successes;
    picked += r.picked;
    sim += r.sim_time;
    wall += r.wall_time;
    for (int o = 0; o < controller::kNumOutcomes; ++o) {
      const auto outcome = static_cast<controller::Outcome>(o);
      if (r.outcome_counts[outcome] > 0)
        outcomes[controller::OutcomeName(outcome)] += r.outcome_counts[outcome];
    }
  }
  if (args.seeds.size() > 1) {
    std::printf(
        "total    %zu episodes, %d attempts, %d successes (%.1f %%), %d picked; %.1f s "
        "simulated in %.1f s\noutcomes",
        args.seeds.size(), attempts, successes, attempts > 0 ? 100.0 * successes / attempts : 0.0,
        picked, sim, wall);
    for (const auto& [name, n] : outcomes) std::printf(" %s %d", name.c_str(), n);
    std::printf("\n");
  }
}

}  // namespace

void AddEpisodeCommand(CLI::App& app) {
  auto args = std::make_shared<EpisodeArgs>();
  EpisodeConfig& c = args->config;
  CLI::App* cmd = app.add_subcommand(
      "episode", "Run grasp episodes: a scene, a detector and the controller in MuJoCo");
  cmd->add_option("--scene", c.scene, "Scene type (orchard, farm) or a scene spec YAML file")
      ->capture_default_str();
  cmd->add_option("--set", c.scene_overrides, "Scene spec override key.sub=value (repeatable)");
  cmd->add_option("--seed", args->seeds, "Scene seed(s); several run one episode each")
      ->capture_default_str();
  cmd->add_option("--spawn", c.spawn, "Index of the spawn pose the vehicle starts at")
      ->capture_default_str();
  cmd->add_option("--detector", c.detector.name, "Detector: color, ffd, onnx or oracle")
      ->capture_default_str();
  cmd->add_option("--weights", c.detector.weights,
                  "Detector weights (ffd: *.safetensors; onnx: *.onnx)");
  cmd->add_option("--score-threshold", c.detector.score_threshold, "Detector score threshold")
      ->capture_default_str();
  cmd->add_option("--targets", c.targets, "Attempts per episode")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--time-limit", c.time_limit, "Simulated seconds per episode at most")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--backend", c.backend, "Renderer backend: osmesa (CPU) or egl")
      ->capture_default_str();
  cmd->add_flag("--video", c.video, "Write OUT/episode.mp4 (chase camera | onboard with boxes)");
  cmd->add_flag("--grasp-trace", c.grasp_trace,
                "Write OUT/grasp.jsonl: every 10 ms from the reach to the drop, the fruit in the "
                "hand's frame, the pads' forces and the vehicle's motion");
  cmd->add_option("--sample-frames", c.sample_frames,
                  "Write this many onboard frames with boxes, evenly spaced, as "
                  "OUT/sample_<frame>.png")
      ->capture_default_str()
      ->check(CLI::Range(0, 100));
  cmd->add_option("--out", c.out_dir,
                  "Output folder: frames.jsonl, attempts.jsonl, episode.json (and the video); "
                  "one subfolder per seed when several");
  cmd->add_option("--ground-truth-every", c.ground_truth_every,
                  "Label every Nth frame for in-loop AP (a segmentation render); 0: none (the "
                  "oracle is labelled every frame regardless)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  AddPipelineOptions(cmd, &args->pipeline);
  cmd->add_flag("--quiet", args->quiet, "No progress line");
  cmd->add_flag("--ideal-sensing", args->ideal_sensing,
                "Perfect depth, no detection latency, an exact IMU, a true calibration and ideal "
                "rotors (realistic by default: docs/sensing.md)");
  cmd->callback([args] {
    if (args->ideal_sensing) SetIdealSensing(&args->config);
    RunEpisodes(*args);
  });
}

}  // namespace ffd::eval
