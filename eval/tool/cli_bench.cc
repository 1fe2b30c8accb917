// ffdtb bench: benchmarks that record their conditions (STYLE.md rule 10). Figures go to
// docs/benchmarks.md with the command that produced them; no timed test asserts on them.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "common/file_io.h"
#include "common/machine_info.h"
#include "common/quantile.h"
#include "eval/tool/cli.h"
#include "eval/tool/scene_arg.h"
#include "sim/renderer.h"
#include "sim/vehicle.h"

namespace ffd::eval {
namespace {

using Clock = std::chrono::steady_clock;

struct RenderBenchArgs {
  std::string scene = "assets/scenes/demo.xml";
  std::uint64_t seed = 0;
  std::vector<std::string> backends = {"all"};
  std::string camera = "onboard";
  int width = 320, height = 256;
  int frames = 300, warmup = 20;
  int physics_steps = 5000;
  std::string json_out;
};

// Puts the vehicle (if the scene has one) in its home pose with hover thrust, so the physics
// figure includes the vehicle's contacts-free flight and the renders show it.
// A generated scene places the vehicle at its first spawn pose (facing a tree or rack).
void PrepareState(const LoadedScene& scene, sim::WorldState* state) {
  const sim::WorldModel& model = scene.model;
  if (!model.HasBody("vehicle")) return;
  const sim::Vehicle vehicle = sim::Vehicle::Find(model);
  vehicle.SetHomePose(state);
  PlaceAtFirstSpawn(scene, state);
  vehicle.SetRotorThrust(state, vehicle.mass * 9.81 / 4, true);
}

void RunRenderBench(const RenderBenchArgs& args) {
  const LoadedScene scene = LoadScene(args.scene, args.seed);
  const sim::WorldModel& model = scene.model;
  model.CameraId(args.camera);
  std::vector<std::string> backends = args.backends;
  const bool all = std::find(backends.begin(), backends.end(), "all") != backends.end();
  if (all) backends = sim::GlContext::CompiledBackends();

  const MachineInfo machine = ToolMachine();
  nlohmann::json report = {{"benchmark", "render"},   {"machine", Describe(machine)},
                           {"scene", model.source()}, {"ngeom", model.mj()->ngeom},
                           {"camera", args.camera},   {"width", args.width},
                           {"height", args.height},   {"frames", args.frames}};
  std::printf(
      "machine  %s\nscene    %s (%d geoms), camera %s, %dx%d, median of %d frames after %d "
      "warm-up\n",
      Describe(machine).c_str(), model.source().c_str(), model.mj()->ngeom, args.camera.c_str(),
      args.width, args.height, args.frames, args.warmup);

  struct Mode {
    const char* name;
    unsigned channels;
  };
  const Mode modes[] = {{"rgb", sim::kRgb},
                        {"rgb+depth", sim::kRgb | sim::kDepth},
                        {"rgb+depth+seg", sim::kRgb | sim::kDepth | sim::kSegmentation}};
  const int steps_per_frame =
      std::max(1, static_cast<int>(std::lround(1.0 / (30.0 * model.timestep()))));
  for (const auto& backend : backends) {
    sim::RendererOptions options;
    options.backend = backend;
    options.width = args.width;
    options.height = args.height;
    std::unique_ptr<sim::Renderer> renderer;
    try {
      renderer = std::make_unique<sim::Renderer>(model, options);
    } catch (const sim::RendererError& e) {
      if (!all) throw;
      std::printf("%-8s unavailable: %s\n", backend.c_str(), e.what());
      report["backends"][backend] = {{"available", false}, {"error", e.what()}};
      continue;
    }
    std::printf("%-8s %s, GL_RENDERER %s, GL %s\n", backend.c_str(), renderer->platform().c_str(),
                renderer->gl_renderer().c_str(), renderer->gl_version().c_str());
    nlohmann::json entry = {{"available", true},
                            {"platform", renderer->platform()},
                            {"gl_renderer", renderer->gl_renderer()}};
    sim::WorldState state(model);
    PrepareState(scene, &state);
    sim::Frame frame;
    for (const Mode& mode : modes) {
      std::vector<double> seconds;
      for (int i = 0; i < args.warmup + args.frames; ++i) {
        for (int s = 0; s < steps_per_frame; ++s)
          sim::Step(model, &state);  // the world moves between frames
        const auto t0 = Clock::now();
        renderer->Render(state, sim::CameraSpec::Named(args.camera), mode.channels, &frame);
        const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
        if (i >= args.warmup) seconds.push_back(dt);
      }
      const double median = Median(seconds);
      // 10th percentile: on a shared machine, closer to the cost on idle cores than the median.
      const double p10 = Quantile(seconds, 0.1);
      std::printf("         %-14s %8.1f frames/s  (median %.3f ms; p10 %.3f ms = %.1f frames/s)\n",
                  mode.name, 1.0 / median, 1e3 * median, 1e3 * p10, 1.0 / p10);
      entry["fps"][mode.name] = 1.0 / median;
      entry["fps_p10"][mode.name] = 1.0 / p10;
    }
    // Cross-check the packed depth readback against MuJoCo's float readback on this GL.
    options.float_depth_readback = true;
    sim::Renderer reference(model, options);
    const sim::Frame fast =
        renderer->Render(state, sim::CameraSpec::Named(args.camera), sim::kDepth);
    const sim::Frame slow =
        reference.Render(state, sim::CameraSpec::Named(args.camera), sim::kDepth);
    double max_diff = 0;
    for (size_t i = 0; i < fast.depth.size(); ++i) {
      max_diff = std::max(max_diff, static_cast<double>(std::abs(fast.depth[i] - slow.depth[i])));
    }
    std::printf("         depth check    max |packed - float readback| = %.2e m over %zu px\n",
                max_diff, fast.depth.size());
    entry["depth_readback_max_diff_m"] = max_diff;
    report["backends"][backend] = entry;
  }

  // Physics in 10 batches: the median batch, and the best one (the machine may be shared; the best
  // batch is the closest to the cost on an idle core).
  sim::WorldState state(model);
  PrepareState(scene, &state);
  const int batches = 10, per_batch = std::max(1, args.physics_steps / batches);
  std::vector<double> batch_us;
  for (int b = 0; b < batches; ++b) {
    const auto t0 = Clock::now();
    for (int i = 0; i < per_batch; ++i) sim::Step(model, &state);
    batch_us.push_back(1e6 * std::chrono::duration<double>(Clock::now() - t0).count() / per_batch);
  }
  const double median_us = Median(batch_us),
               best_us = *std::min_element(batch_us.begin(), batch_us.end());
  const double steps_per_second = 1e6 / median_us;
  std::printf(
      "physics  %.0f steps/s (median %.1f us/step, best batch %.1f us/step; timestep %.4f s, %d x "
      "%d steps, "
      "nv %d, health: %d unstable)\n",
      steps_per_second, median_us, best_us, model.timestep(), batches, per_batch, model.mj()->nv,
      state.health().unstable_steps);
  report["physics_us_per_step_median"] = median_us;
  report["physics_us_per_step_best_batch"] = best_us;
  report["physics_steps_per_second"] = steps_per_second;
  if (!args.json_out.empty()) {
    WriteFileAtomic(args.json_out, report.dump(2) + "\n");
    std::printf("wrote    %s\n", args.json_out.c_str());
  }
}

void AddRenderBench(CLI::App& bench) {
  auto args = std::make_shared<RenderBenchArgs>();
  CLI::App* cmd = bench.add_subcommand("render",
                                       "Median frames/s for RGB, RGB+depth, RGB+depth+segmentation "
                                       "per backend, and physics steps/s");
  cmd->add_option("--scene", args->scene, SceneArgHelp())->capture_default_str();
  cmd->add_option("--seed", args->seed, "Scene seed when --scene names a scene type")
      ->capture_default_str();
  cmd->add_option("--backend", args->backends, "Backends to measure: all, osmesa, egl")
      ->capture_default_str();
  cmd->add_option("--camera", args->camera, "Model camera to render from")->capture_default_str();
  AddImageSizeOptions(cmd, &args->width, &args->height);
  cmd->add_option("--frames", args->frames, "Timed frames per mode")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--warmup", args->warmup, "Untimed frames first")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--physics-steps", args->physics_steps, "Timed physics steps")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000000));
  cmd->add_option("--json", args->json_out, "Also write the figures as JSON to this file");
  cmd->callback([args] { RunRenderBench(*args); });
}

}  // namespace

void AddBenchCommand(CLI::App& app) {
  CLI::App* bench = app.add_subcommand(
      "bench", "Benchmarks that print their figures with machine and build details");
  bench->require_subcommand(1);
  AddRenderBench(*bench);
  AddMetricsBench(*bench);
#ifdef FFDTB_HAVE_DETECTORS
  AddDetectorBench(*bench);
#endif
#ifdef FFDTB_HAVE_EPISODE
  AddEpisodeBench(*bench);
#endif
}

}  // namespace ffd::eval
