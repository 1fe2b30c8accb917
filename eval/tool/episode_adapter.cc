#include "eval/tool/episode_adapter.h"

#include <cmath>
#include <string>

#include "controller/outcome.h"
#include "eval/experiment/output_paths.h"
#include "eval/experiment/run_identity.h"
#include "eval/experiment/scenario.h"
#include "eval/runner/episode.h"
#include "eval/tool/cli.h"

namespace ffd::eval {
namespace {

std::string EpisodeRecordingDir(const std::string& recordings_dir, uint64_t episode_seed) {
  return SafeJoin(recordings_dir, "episode_" + std::to_string(episode_seed));
}

EpisodeConfig ConfigFor(const ResolvedScenario& r, uint64_t seed,
                        const std::string& recordings_dir) {
  const Scenario& s = r.scenario;
  EpisodeConfig c;
  c.scene_spec = r.scene_spec;
  c.seed = r.SceneSeed(seed);
  c.spawn = static_cast<int>(s.vehicle.spawn);
  c.start_offset = {s.vehicle.offset[0], s.vehicle.offset[1], s.vehicle.offset[2]};
  c.start_yaw_offset = s.vehicle.yaw_offset_deg * M_PI / 180;
  c.detector = {s.detector.name, DetectorWeightsFile(s.detector),
                static_cast<float>(s.detector.score_threshold), s.detector.config};
  c.odometry = s.odometry;
  c.controller.servo_speed = s.controller.approach_speed;
  c.controller.max_pull_force = s.controller.max_pull_force;
  c.controller.pull_timeout = s.controller.pull_timeout;
  c.controller.attempt_timeout = s.controller.attempt_timeout;
  c.controller.min_track_score = s.controller.min_track_score;
  c.controller.bearing_updates = s.controller.bearing_updates;
  c.controller.visibility_aware_misses = s.controller.visibility_misses;
  c.sensor = s.sensor;
  c.depth = s.sensing.depth;
  c.detection_latency = s.sensing.latency;
  c.imu = s.sensing.imu;
  c.calibration = s.sensing.calibration;
  c.rotors = s.sensing.rotors;
  if (s.sensing.ideal) SetIdealSensing(&c);
  c.wind = s.wind;
  c.targets = static_cast<int>(s.task.target_fruit);
  c.time_limit = s.task.time_limit;
  c.ground_truth_every = static_cast<int>(s.record.ground_truth_every);
  // What a person watches goes to a folder per episode; the run's own files come from the records.
  if (!recordings_dir.empty() &&
      (s.record.video || s.record.sample_frames > 0 || s.record.diagnostics)) {
    c.video = s.record.video;
    c.sample_frames = static_cast<int>(s.record.sample_frames);
    c.out_dir = EpisodeRecordingDir(recordings_dir, seed);
    // The run's detections.json and ground_truth.json hold the boxes; frames.jsonl adds what
    // the controller made of each, when asked for.
    c.log_frames = s.record.diagnostics;
  }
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
  record.skipped_unreachable = result.skipped_unreachable;
  record.skipped_pickable = result.skipped_pickable;
  record.frames = result.evaluated_frames;
  if (result.frames > 0)
    record.detector_latency_ms.assign(static_cast<size_t>(result.frames),
                                      result.detector_latency_ms);
  for (const auto& [stage, seconds] : result.stages.Named())
    if (std::string(stage) != "video") record.stage_seconds[stage] = seconds;
  return record;
}

}  // namespace

EpisodeFn MakeEpisodeFn(const std::string& recordings_dir, EpisodeTimeFn progress, bool pipelined) {
  return [recordings_dir, progress, pipelined](const ResolvedScenario& scenario, uint64_t seed) {
    EpisodeConfig config = ConfigFor(scenario, seed, recordings_dir);
    config.pipelined_detection = pipelined;
    EpisodeCallbacks callbacks;
    if (progress)
      callbacks.progress = [&](const EpisodeProgress& p) { progress(seed, p.sim_time); };
    return RecordFor(RunEpisode(config, &callbacks), config);
  };
}

}  // namespace ffd::eval
