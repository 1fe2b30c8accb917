#include "eval/episode_adapter.h"

#include <stdexcept>

#include "controller/outcome.h"
#include "eval/cli.h"
#include "eval/episode.h"
#include "eval/scenario.h"

namespace ffd::eval {
namespace {

// Effects the scenario format holds but the episode loop does not apply yet: refuse them rather
// than report results that silently ignored them.
void RequireUnsupportedEffectsOff(const Scenario& s) {
  const SensorEffectParams sensor_defaults;
  const bool sensor = s.sensor.exposure_ev != sensor_defaults.exposure_ev ||
                      s.sensor.gaussian_noise != sensor_defaults.gaussian_noise ||
                      s.sensor.shot_noise_full_well != sensor_defaults.shot_noise_full_well ||
                      s.sensor.motion_blur != sensor_defaults.motion_blur ||
                      s.sensor.jpeg_quality != sensor_defaults.jpeg_quality;
  if (sensor)
    throw std::invalid_argument(
        "sensor.*: sensor effects are not applied inside episodes yet (detector-only use: "
        "eval/sensor_effects.h); leave them at their defaults for ffdtb run");
  if (s.wind.mean_speed != 0 || s.wind.turbulence != 0 || s.wind.gust_rate != 0)
    throw std::invalid_argument(
        "wind.*: wind forces are not applied inside episodes yet; leave wind at 0 for ffdtb run");
  if (s.controller.pull_timeout != ControllerSection{}.pull_timeout)
    throw std::invalid_argument("controller.pull_timeout: not passed to the controller yet");
  if (s.vehicle.offset != std::array<double, 3>{0, 0, 0} || s.vehicle.yaw_offset_deg != 0)
    throw std::invalid_argument(
        "vehicle.offset / vehicle.yaw_offset_deg: episodes start at the spawn pose itself yet");
}

EpisodeConfig ConfigFor(const ResolvedScenario& r, uint64_t seed) {
  const Scenario& s = r.scenario;
  RequireUnsupportedEffectsOff(s);
  EpisodeConfig c;
  c.scene_spec = r.scene_spec;
  c.seed = r.SceneSeed(seed);
  c.spawn = static_cast<int>(s.vehicle.spawn);
  c.detector = {s.detector.name, s.detector.weights, static_cast<float>(s.detector.score_threshold),
                s.detector.config};
  if (c.detector.name == "ffd" && c.detector.weights.empty())
    c.detector.weights = ResolveAssetPath("assets/models/ffd_default.safetensors");
  c.odometry = {s.odometry.latency,        s.odometry.position_noise, s.odometry.position_bias,
                s.odometry.drift_rate,     s.odometry.velocity_noise, s.odometry.attitude_noise,
                s.odometry.yaw_drift_rate, s.odometry.rate_noise};
  c.controller.servo_speed = s.controller.approach_speed;
  c.controller.max_pull_force = s.controller.max_pull_force;
  c.controller.attempt_timeout = s.controller.attempt_timeout;
  c.controller.min_track_score = s.controller.min_track_score;
  c.targets = static_cast<int>(s.task.target_fruit);
  c.time_limit = s.task.time_limit;
  c.video = false;  // record.video needs an output folder per episode: `ffdtb episode --video`
  c.out_dir.clear();
  return c;
}

EpisodeRecord RecordFor(const EpisodeResult& result, const EpisodeConfig& config) {
  EpisodeRecord record;
  record.status = result.end == EpisodeEnd::kDiverged
                      ? (result.health.bad_state_steps > 0 ? "nan" : "unstable")
                      : "ok";
  if (record.status != "ok") record.message = "simulation diverged";
  record.target_fruit = config.targets;
  record.sim_time = result.sim_time;
  record.image_width = config.width;
  record.image_height = config.height;
  for (const auto& a : result.attempts) {
    AttemptSummary s;
    s.outcome = controller::OutcomeName(a.outcome);
    s.success = a.success;
    s.picked = a.picked || a.success;
    s.start_time = a.start_time;
    s.duration = a.end_time - a.start_time;
    record.attempts.push_back(s);
  }
  if (result.frames > 0)
    record.detector_latency_ms.assign(static_cast<size_t>(result.frames),
                                      result.detector_latency_ms);
  record.stage_seconds = {{"physics", result.stages.physics}, {"render", result.stages.render},
                          {"label", result.stages.label},     {"detect", result.stages.detect},
                          {"control", result.stages.control}, {"log", result.stages.log},
                          {"judge", result.stages.judge}};
  return record;
}

}  // namespace

void CheckEpisodeSupport(const ResolvedScenario& scenario) {
  RequireUnsupportedEffectsOff(scenario.scenario);
}

EpisodeFn MakeEpisodeFn() {
  return [](const ResolvedScenario& scenario, uint64_t seed) {
    const EpisodeConfig config = ConfigFor(scenario, seed);
    return RecordFor(RunEpisode(config), config);
  };
}

}  // namespace ffd::eval
