// The episode runner: one scene, one vehicle, one detector and the controller in a closed loop
// (ARCHITECTURE.md: eval/ is the only module that wires sim + scenes + detector + controller).
// Physics steps at `physics_hz`; every camera tick (exactly `camera_hz`, never slowed) renders the
// onboard RGB-D frame, labels it (when ground truth is needed), runs the detector and hands the
// controller a frame; the controller's Command drives the actuators every physics tick. The
// vehicle moves only through its rotor thrusts; fruit are held only by finger contact (checked).
// Attempts are judged from sim truth at the end. Same config and seed: the same attempts.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "controller/odometry_error_model.h"
#include "controller/outcome.h"
#include "detector/registry.h"
#include "eval/effects/calibration_error.h"
#include "eval/effects/detection_latency.h"
#include "eval/effects/imu_model.h"
#include "eval/effects/rotor_model.h"
#include "eval/effects/sensor_effects.h"
#include "eval/effects/stereo_depth.h"
#include "eval/effects/wind.h"
#include "eval/metrics/detection_types.h"
#include "scenes/scene_spec.h"
#include "sim/frame.h"
#include "sim/world_state.h"

namespace ffd::eval {

// Controller settings an episode may change; unset fields keep the values eval derives from the
// scene (scan, bin, fruit size) or the controller's defaults. The scenario layer maps keys here.
struct ControllerOverrides {
  std::optional<double> min_detection_score;    // detections below this are not localised
  std::optional<double> min_track_score;        // tracks below this mean score are not picked
  std::optional<bool> bearing_updates;          // boxes refused for their depth feed tracks as rays
  std::optional<bool> visibility_aware_misses;  // a track is missed only when it should be seen
  std::optional<double> servo_speed;            // m/s, visual-servo approach speed
  std::optional<double> max_pull_force;         // N, sustained pull above this aborts
  std::optional<double> pull_timeout;           // s, pulling without the stem breaking
  std::optional<double> attempt_timeout;        // s, select to drop
  std::optional<double> drop_height;            // m, grasp centre above the bin's rim at release
};

struct EpisodeConfig {
  // Scene: a registered type ("orchard", "farm": its default spec) or a scene spec YAML file,
  // generated with `seed`, then `scene_overrides` ("key.sub=value", as `ffdtb scene spec --set`).
  std::string scene = "orchard";
  std::vector<std::string> scene_overrides;
  // A resolved scene spec (scenarios resolve theirs); when set, `scene` and `scene_overrides`
  // are not read.
  std::optional<scenes::SceneSpec> scene_spec;
  std::uint64_t seed = 0;  // scene seed; odometry and every other stream derive from it
  int spawn = 0;           // index into SceneInfo::spawn: where the vehicle starts, hovering
  Eigen::Vector3d start_offset = Eigen::Vector3d::Zero();  // m, world, added to the spawn position
  double start_yaw_offset = 0;                             // rad, added to the spawn yaw

  // Detector (detector/registry.h); "oracle" is fed each frame's ground truth by eval.
  detector::DetectorSpec detector{"oracle", "", 0.5f, ""};

  // Onboard odometry: truth through this error model, seeded from `seed` (controller/README.md).
  controller::OdometryErrorParams odometry;
  ControllerOverrides controller;

  // Camera effects on every onboard RGB frame before the detector sees it (the controller, the
  // video and the logs get the same perturbed frame; depth is not perturbed). Noise is seeded from
  // `seed` and the frame index; motion blur follows the onboard camera's velocity at the frame.
  SensorEffectParams sensor;
  // Realistic sensing, each part with its own `ideal` switch (docs/sensing.md): the depth the
  // controller gets is a D435-like stereo measurement of the rendered depth; the IMU reads
  // through a MEMS noise, bias and vibration model; detections reach the controller after the
  // detector's latency, and frames the busy detector cannot take are dropped. Seeded from `seed`.
  StereoDepthParams depth;
  ImuErrorParams imu;
  DetectionLatencyParams detection_latency;
  // Run the detector on its own thread, overlapping the stereo depth, physics and control the
  // detection latency leaves before its boxes arrive (issue 18): frame k's boxes are waited for
  // only when the latency model delivers them, so the results are those of the serial loop, bit
  // for bit. Off by default: on 2 cores, where the detector already uses both, the third thread
  // cost 7 % (docs/benchmarks.md, "Pipelined detection"). Ignored (serial) with the video or
  // frame samples, which draw each frame's boxes as it is taken.
  bool pipelined_detection = false;
  // What the vehicle believes of its camera (intrinsics, mount), and what its rotors and battery
  // make of the thrust commands; seeded from `seed`.
  CalibrationErrorParams calibration;
  RotorModelParams rotors;
  // Wind: its drag force on the vehicle body (xfrc_applied at the body's centre of mass, world),
  // updated every physics step; the gust process is seeded from `seed`.
  WindParams wind;

  int targets = 1;          // the episode ends once this many attempts ended (any outcome)
  double time_limit = 120;  // s, simulated; the episode ends here at the latest
  double settle_time = 2;   // s, simulated after the last attempt, so dropped fruit come to rest

  double physics_hz = 500;  // physics rate (overrides the MJCF's timestep)
  double camera_hz = 30;    // onboard camera rate, exact: a frame every 1/camera_hz s of sim time
  int width = 320;          // px, onboard camera
  int height = 256;         // px
  std::string backend = "osmesa";  // renderer: osmesa (CPU) or egl
  // In-loop AP: every Nth camera frame (0, N, 2N, ...) is labelled (a segmentation render) and
  // its ground truth and detections kept in EpisodeResult::evaluated_frames; 0: none. The oracle
  // is labelled every frame regardless (the labels are its input), at no extra cost.
  int ground_truth_every = 3;

  // Output folder for frames.jsonl, attempts.jsonl, episode.json and the videos; empty: nothing
  // is written. Nothing is written outside it.
  std::string out_dir;
  bool log_frames = true;  // frames.jsonl: detections and ground truth of every camera frame
  // episode.mp4: a chase camera beside the onboard view with the boxes drawn, and
  // snapshots/*.png of that picture at each grasp, pull and drop.
  bool video = false;
  // sample_<frame>.png: this many onboard frames with their boxes, evenly spaced over the
  // episode (eval/runner/episode_video.h, FrameSampler); 0: none.
  int sample_frames = 0;
  // grasp.jsonl: every 10 ms from the reach to the drop, the fruit in the hand's frame, the pads'
  // forces and the vehicle's motion (eval/runner/grasp_trace.h).
  bool grasp_trace = false;
};

// One grasp attempt: the mission's own verdict and eval's judgement from sim truth.
struct AttemptRecord {
  int index = 0;  // 0, 1, ... in the order attempts ended
  // The mission's verdict, or knocked_off where the judge saw the stem break before any hold.
  controller::Outcome outcome = controller::Outcome::kTimeout;
  int track_id = -1;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // m, world, the tracked target when chosen
  double start_time = 0, end_time = 0;               // s, sim time
  // Truth: the fruit the attempt went for (SceneInfo::fruit index; -1: none within 10 cm).
  int fruit = -1;
  double target_error = 0;      // m, tracked target to that fruit's true position at selection
  bool fruit_pickable = false;  // a free body on a stem (static fruit cannot be picked)
  bool stem_released = false;   // its stem weld broke during the episode
  bool picked = false;          // detached and held between both pads for >= 2 s
  bool held = false;            // a hold between both pads began during this attempt
  // Truth: its stem broke during the attempt before any hold began (brushed off the stem); the
  // outcome is then knocked_off, whatever the mission made of it (often lost_track), unless the
  // fruit was held after all and ended in the bin (a success).
  bool knocked_off = false;
  bool in_bin = false;  // at rest inside the bin's volume at the end of the episode
  Eigen::Vector3d fruit_end = Eigen::Vector3d::Zero();  // m, world, that fruit at the end
  // Truth: held by both pads in this attempt, stem released, and the fruit at rest in the bin.
  bool success = false;
};

// Wall-clock seconds per stage of the loop.
struct StageTimes {
  double physics = 0;  // sim::Step
  double render = 0;   // onboard RGB + depth (+ segmentation when labelling)
  double label = 0;    // scenes::Labeler
  double effects = 0;  // sensor effects on the frame
  double detect = 0;   // Detector::Detect
  double control = 0;  // odometry model, Observation, Controller::Update, actuators
  double video = 0;    // chase-camera render, drawing, encoding, sample frames
  double log = 0;      // JSON Lines
  double judge = 0;    // per-step truth checks (held, attachment)
  // Pipelined detection: `detect` is then the detection thread's time, overlapped with the
  // stages above, and this the loop's wait for boxes the latency model delivered (in the sum).
  double detect_wait = 0;
  // Every stage by name, in the order above.
  std::vector<std::pair<const char*, double>> Named() const;
};

enum class EpisodeEnd { kTargetsDone, kMissionDone, kTimeLimit, kDiverged };
const char* EpisodeEndName(EpisodeEnd end);

// Attempts counted by the mission's outcome; names appear only in files (OutcomeCountsToJson).
struct OutcomeCounts {
  std::array<int, controller::kNumOutcomes> n{};
  int& operator[](controller::Outcome o) { return n[static_cast<int>(o)]; }
  int operator[](controller::Outcome o) const { return n[static_cast<int>(o)]; }
};

struct EpisodeResult {
  std::string scene;  // type name
  std::uint64_t seed = 0;
  std::string detector;
  bool detector_uses_ground_truth = false;
  std::vector<AttemptRecord> attempts;
  int successes = 0;  // judged from truth
  int picked = 0;
  OutcomeCounts outcome_counts;  // attempts by the mission's outcome
  // Tracks the mission passed over before committing (no corridor): not attempts. Truth sorts
  // them: at a pickable fruit, at a static one, or at none (a false detection's track).
  struct Skipped {
    int track_id = -1;
    double time = 0;                                   // s
    Eigen::Vector3d target = Eigen::Vector3d::Zero();  // m, world, the tracked position
    int fruit = -1;  // SceneInfo::fruit index within 10 cm; -1 none
    bool fruit_pickable = false;
  };
  std::vector<Skipped> skipped;
  int skipped_unreachable = 0;     // skipped.size()
  int skipped_pickable = 0;        // of them, at a pickable fruit
  OutcomeCounts retried_outcomes;  // failures retried within an attempt, by outcome
  EpisodeEnd end = EpisodeEnd::kTimeLimit;
  sim::SimHealth health;
  // Attachment violations found in the model (must be empty: fruit held by contact only).
  std::vector<std::string> attachment_violations;

  Eigen::Vector3d final_position = Eigen::Vector3d::Zero();  // m, vehicle body origin at the end

  double sim_time = 0;    // s
  double wall_time = 0;   // s, the whole loop (scene generation and compilation excluded)
  double setup_time = 0;  // s, scene generation, compilation, renderer and detector start
  long physics_steps = 0;
  int frames = 0;     // camera frames
  StageTimes stages;  // s, wall
  // The labelled frames (EpisodeConfig::ground_truth_every): ground truth (fallen fruit marked
  // ignore: they are not picking targets) and the detections the controller got.
  std::vector<FrameRecord> evaluated_frames;
  double detector_latency_ms = 0;  // mean of Detector::last_latency_ms over frames
  double detector_latency_max_ms = 0;
  // The odometry's error scale near foliage (OdometryErrorModel::degradation), over frames.
  double odometry_degradation_mean = 1;
  double odometry_degradation_max = 1;
  int odometry_degraded_frames = 0;  // frames whose trackable share was below the nominal one
  int frames_dropped = 0;            // camera frames the busy detector could not take
  double detection_delay_ms = 0;     // mean capture-to-controller delay of the detections
  // Real-time factor of the stage: sim_time / stage wall time (> 1: faster than real time).
  double RealTimeFactor(double stage_seconds) const;
};

// What a caller can watch while an episode runs (progress lines, tests). Never changes results.
struct EpisodeProgress {
  double sim_time = 0, wall_time = 0;  // s
  int frames = 0;
  int attempts = 0, successes_so_far = 0;  // successes: the mission's own verdicts
  std::string phase;                       // mission phase name
};
// One physics step just taken, for EpisodeCallbacks::step.
struct EpisodeStep {
  double time = 0;            // s, simulated, after the step
  bool attempt_open = false;  // the mission has a grasp attempt under way
  sim::WorldState* state = nullptr;
};

struct EpisodeCallbacks {
  std::function<void(const EpisodeProgress&)> progress;  // about once per simulated second
  std::function<void(const AttemptRecord&)> attempt;     // as each attempt ends (not yet judged)
  std::function<void(const sim::Frame&)> frame;  // each onboard frame as the detector gets it
  // After each physics step, before the health check and the judge: it may change the state, to
  // push the vehicle or plant a fault (episode_test plants a NaN velocity mid-attempt). MuJoCo
  // sees a change at the next step, as it would see its own divergence.
  std::function<void(const EpisodeStep&)> step;
};

// Switches every realistic-sensing part of `config` to ideal: depth, detection latency, IMU,
// calibration and rotors (the camera look and odometry have their own switches).
void SetIdealSensing(EpisodeConfig* config);

// One episode as a stepper, so that one driver can step many (STYLE.md rule 2):
//   Episode e(config);  while (e.Step()) {}  EpisodeResult r = e.Finish();
// The constructor builds the scene, vehicle, controller, detector and renderer, and throws
// std::invalid_argument / scenes::SpecError / sim::ModelError for bad configuration (naming the
// field and value). Each Step() is one physics tick through the stages: sense; when a camera frame
// is due, render, label, camera effects, detect and record; control; physics; judge. It returns
// false once the episode has ended (targets done and settled, the mission done, the time limit,
// or a simulator anomaly: EpisodeEnd::kDiverged, never an exception). Finish() judges the
// attempts from sim truth and writes the logs; call it once, after the last Step(). Episodes share
// nothing but MuJoCo's setup lock, so any number may be stepped side by side.
class Episode {
 public:
  explicit Episode(const EpisodeConfig& config, const EpisodeCallbacks* callbacks = nullptr);
  ~Episode();
  Episode(const Episode&) = delete;
  Episode& operator=(const Episode&) = delete;

  bool Step();
  EpisodeResult Finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One episode to its end: Episode's loop.
EpisodeResult RunEpisode(const EpisodeConfig& config, const EpisodeCallbacks* callbacks = nullptr);

// The episodes of `configs` stepped side by side on this thread, one tick of each in turn, as a
// batched driver steps them; their results, in order, are those RunEpisode gives each alone.
std::vector<EpisodeResult> RunEpisodesInterleaved(const std::vector<EpisodeConfig>& configs);

}  // namespace ffd::eval
