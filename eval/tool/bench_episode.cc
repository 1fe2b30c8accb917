// `ffdtb bench episode`: the closed loop's speed. Runs whole episodes (a scene, a detector, the
// controller, realistic sensing unless --ideal-sensing) and prints, per episode and in total, the
// real-time factor (simulated / wall seconds) and each stage's share of the wall time, so that
// issue 18's targets (>= 1x real time with FFD on 2 cores) are measured, not guessed.
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/assets.h"
#include "common/machine_info.h"
#include "eval/runner/episode.h"
#include "eval/tool/cli.h"

namespace ffd::eval {
namespace {

struct EpisodeBenchArgs {
  EpisodeConfig config;
  std::vector<std::uint64_t> seeds = {0};
  bool ideal_sensing = false;
  PipelineChoice pipeline;
};

void RunEpisodeBench(const EpisodeBenchArgs& args) {
  EpisodeConfig base = args.config;
  base.pipelined_detection = args.pipeline.For(1);
  if (base.detector.name == "ffd" && base.detector.weights.empty())
    base.detector.weights = ResolveAssetPath("assets/models/ffd_default.safetensors");
  if (args.ideal_sensing) SetIdealSensing(&base);
  std::printf("machine  %s\n", Describe(ToolMachine()).c_str());
  std::printf("episode  %s, detector %s, %d targets, %.0f s limit, backend %s, sensing %s\n",
              base.scene.c_str(), base.detector.name.c_str(), base.targets, base.time_limit,
              base.backend.c_str(), args.ideal_sensing ? "ideal" : "realistic");
  std::printf("%-6s %8s %8s %9s", "seed", "sim_s", "wall_s", "real-time");
  const auto stages = StageTimes().Named();
  for (const auto& stage : stages) std::printf(" %8s", stage.first);
  std::printf("\n");
  double sim = 0, wall = 0;
  std::map<std::string, double> stage_total;
  for (const std::uint64_t seed : args.seeds) {
    EpisodeConfig c = base;
    c.seed = seed;
    const EpisodeResult r = RunEpisode(c);
    std::printf("%-6llu %8.1f %8.1f %8.2fx", static_cast<unsigned long long>(seed), r.sim_time,
                r.wall_time, r.RealTimeFactor(r.wall_time));
    for (const auto& [name, seconds] : r.stages.Named()) {
      std::printf(" %7.1f%%", r.wall_time > 0 ? 100 * seconds / r.wall_time : 0.0);
      stage_total[name] += seconds;
    }
    std::printf("\n");
    sim += r.sim_time;
    wall += r.wall_time;
  }
  std::printf("%-6s %8.1f %8.1f %8.2fx", "all", sim, wall, wall > 0 ? sim / wall : 0.0);
  for (const auto& stage : stages)
    std::printf(" %7.1f%%", wall > 0 ? 100 * stage_total[stage.first] / wall : 0.0);
  std::printf(
      "\n(stage shares of the loop's wall time; scene setup excluded; %s)\n",
      base.pipelined_detection
          ? "pipelined: detect runs on its own thread beside the others, detect_wait is the "
            "loop's wait for it"
          : "serial");
}

}  // namespace

void AddEpisodeBench(CLI::App& bench) {
  auto args = std::make_shared<EpisodeBenchArgs>();
  EpisodeConfig& c = args->config;
  c.detector.name = "ffd";
  c.detector.score_threshold = 0.3f;
  c.targets = 3;
  c.scene = "farm";
  CLI::App* cmd = bench.add_subcommand(
      "episode", "Real-time factor and stage shares of whole closed-loop episodes");
  cmd->add_option("--scene", c.scene, "Scene type (orchard, farm) or a scene spec YAML file")
      ->capture_default_str();
  cmd->add_option("--seed", args->seeds, "Scene seed(s), one episode each")->capture_default_str();
  cmd->add_option("--detector", c.detector.name, "Detector: color, ffd, onnx or oracle")
      ->capture_default_str();
  cmd->add_option("--weights", c.detector.weights, "Detector weights (ffd: the shipped model)");
  cmd->add_option("--targets", c.targets, "Attempts per episode")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--time-limit", c.time_limit, "Simulated seconds per episode at most")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--backend", c.backend, "Renderer backend: osmesa (CPU) or egl")
      ->capture_default_str();
  AddPipelineOptions(cmd, &args->pipeline);
  cmd->add_flag("--ideal-sensing", args->ideal_sensing,
                "Perfect depth, no detection latency, an exact IMU, a true calibration and ideal "
                "rotors");
  cmd->callback([args] { RunEpisodeBench(*args); });
}

}  // namespace ffd::eval
