#include "eval/runner/episode.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "controller/controller.h"
#include "detector/oracle_detector.h"
#include "eval/runner/episode_judge.h"
#include "eval/runner/episode_log.h"
#include "eval/runner/episode_setup.h"
#include "eval/runner/episode_video.h"
#include "eval/runner/grasp_trace.h"
#include "eval/runner/label_boxes.h"
#include "eval/runner/vehicle_io.h"
#include "scenes/label.h"
#include "scenes/registry.h"
#include "scenes/seeds.h"
#include "scenes/viewpoints.h"
#include "sim/renderer.h"

namespace ffd::eval {
namespace {

using Clock = std::chrono::steady_clock;

// Adds the wall time of its scope to `*seconds`.
class StageTimer {
 public:
  explicit StageTimer(double* seconds) : seconds_(seconds), start_(Clock::now()) {}
  ~StageTimer() { *seconds_ += std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  double* seconds_;
  Clock::time_point start_;
};

double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void Validate(const EpisodeConfig& c) {
  auto bad = [](const std::string& key, double value, const std::string& valid) {
    std::ostringstream s;
    s << key << ": " << value << " is out of range; valid: " << valid;
    throw std::invalid_argument(s.str());
  };
  if (c.targets < 1) bad("targets", c.targets, ">= 1");
  if (!(c.time_limit > 0)) bad("time_limit", c.time_limit, "> 0 s");
  if (!(c.settle_time >= 0)) bad("settle_time", c.settle_time, ">= 0 s");
  if (!(c.physics_hz >= 100 && c.physics_hz <= 10000))
    bad("physics_hz", c.physics_hz, "[100, 10000]");
  if (!(c.camera_hz > 0 && c.camera_hz <= c.physics_hz))
    bad("camera_hz", c.camera_hz, "(0, physics_hz]");
  if (c.width < 16 || c.width > 4096) bad("width", c.width, "[16, 4096] px");
  if (c.height < 16 || c.height > 4096) bad("height", c.height, "[16, 4096] px");
  if (c.ground_truth_every < 0)
    bad("ground_truth_every", c.ground_truth_every, ">= 0 (0: no in-loop ground truth)");
  if (c.video && c.out_dir.empty())
    throw std::invalid_argument("video: needs out_dir (the folder the MP4 is written to)");
  if (c.grasp_trace && c.out_dir.empty())
    throw std::invalid_argument(
        "grasp_trace: needs out_dir (the folder grasp.jsonl is written to)");
  if (c.sample_frames < 0 || c.sample_frames > 100)
    bad("sample_frames", c.sample_frames, "[0, 100]");
  if (c.sample_frames > 0 && c.out_dir.empty())
    throw std::invalid_argument(
        "sample_frames: needs out_dir (the folder the PNGs are written to)");
}

scenes::SceneSpec SpecFor(const EpisodeConfig& c) {
  if (c.scene_spec) return *c.scene_spec;
  const std::string ext = std::filesystem::path(c.scene).extension().string();
  scenes::SceneSpec spec = (ext == ".yaml" || ext == ".yml") ? scenes::LoadSceneSpec(c.scene)
                                                             : scenes::DefaultSpec(c.scene);
  for (const std::string& o : c.scene_overrides) scenes::ApplyOverride(&spec, o);
  return spec;
}

// The oracle's input: the labelled hanging fruit (fallen fruit are not picking targets).
std::vector<ffd::Detection> OracleBoxes(const scenes::GroundTruth& truth) {
  std::vector<ffd::Detection> out;
  for (const scenes::FruitLabel& l : truth.fruit) {
    if (l.ignore || l.on_ground || l.visible_pixels == 0) continue;
    out.push_back({l.box, 1.0});
  }
  return out;
}

FrameRecord EvaluatedFrame(int index, double time, const scenes::GroundTruth& truth,
                           const std::vector<ffd::Detection>& detections) {
  FrameRecord f;
  f.frame = index;
  f.time = time;
  f.gt = LabelBoxes(truth, /*fallen_as_ignore=*/true);
  for (const ffd::Detection& d : detections) {
    Detection e;  // the metrics' record: the box in an image
    e.bbox = d.box;
    e.score = d.score;
    f.detections.push_back(e);
  }
  return f;
}

// The onboard camera's velocity (OpenCV camera axes) at `frame`, for motion blur.
CameraMotion OnboardCameraMotion(const sim::Vehicle& vehicle, const sim::WorldState& state,
                                 const sim::Frame& frame, double frame_interval) {
  const sim::Twist v = sim::CameraVelocity(state, vehicle.onboard_camera);
  const Eigen::Matrix3d R_camera_world = frame.T_world_camera.linear().transpose();
  const Eigen::Vector3d w = R_camera_world * v.angular;
  const Eigen::Vector3d u = R_camera_world * v.linear;
  CameraMotion m;
  m.angular_velocity = {w.x(), w.y(), w.z()};
  m.linear_velocity = {u.x(), u.y(), u.z()};
  m.frame_interval = frame_interval;
  return m;
}

// Applies the camera (its look unless ideal, then the perturbations) to `frame->rgb` in place.
void PerturbFrame(const SensorEffectParams& params, const CameraMotion& motion, uint64_t seed,
                  sim::Frame* frame) {
  const cv::Mat rgb(frame->height(), frame->width(), CV_8UC3, frame->rgb.data());
  const cv::Mat out =
      ApplyCamera(rgb, params, motion, {frame->intrinsics.fx, frame->intrinsics.fy}, seed);
  out.copyTo(rgb);
}

// The IMU's reading of the simulator's exact one through its error model.
controller::ImuSample MeasureImu(ImuErrorModel* model, double t, const controller::ImuSample& exact,
                                 double dt) {
  ImuReading truth;
  truth.gyro = exact.gyro;
  truth.accel = exact.accel;
  const ImuReading r = model->Apply(t, truth, dt);
  controller::ImuSample out;
  out.gyro = r.gyro;
  out.accel = r.accel;
  return out;
}

// What the detector made of one frame, on the detection thread when pipelined.
struct DetectorOutput {
  std::vector<ffd::Detection> detections;
  double latency_ms = 0;  // Detector::last_latency_ms
};

// A frame the detector took, on its way to the controller: the boxes (or, pipelined, the promise
// of them) and the depth they go with, and what its frames.jsonl line needs, written once the
// controller has used the boxes.
struct DetectedFrame {
  std::vector<float> depth;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  std::shared_future<DetectorOutput> output;
  std::vector<ffd::Detection> detections;  // `output`'s, once collected
  int index = 0;
  double time = 0;        // s, capture
  bool evaluate = false;  // kept for the in-loop AP
  std::optional<scenes::GroundTruth> truth;
  double latency_ms = 0;
  std::string phase;
};

}  // namespace

const char* EpisodeEndName(EpisodeEnd end) {
  switch (end) {
    case EpisodeEnd::kTargetsDone:
      return "targets_done";
    case EpisodeEnd::kMissionDone:
      return "mission_done";
    case EpisodeEnd::kTimeLimit:
      return "time_limit";
    case EpisodeEnd::kDiverged:
      return "diverged";
  }
  return "unknown";
}

std::vector<std::pair<const char*, double>> StageTimes::Named() const {
  return {{"physics", physics}, {"render", render},          {"label", label}, {"effects", effects},
          {"detect", detect},   {"control", control},        {"video", video}, {"log", log},
          {"judge", judge},     {"detect_wait", detect_wait}};
}

double EpisodeResult::RealTimeFactor(double stage_seconds) const {
  return stage_seconds > 0 ? sim_time / stage_seconds : 0.0;
}

void SetIdealSensing(EpisodeConfig* c) {
  c->depth.ideal = c->detection_latency.ideal = c->imu.ideal = c->calibration.ideal =
      c->rotors.ideal = true;
}

namespace {

// MuJoCo 2.2.2's XML compiler and GL loader (mjr_makeContext) keep global state, and parallel
// episodes (`-j N`) crashed in them: an episode's setup and its teardown take turns.
std::mutex& SetupMutex() {
  static std::mutex mutex;
  return mutex;
}

sim::LoadOptions LoadOptionsFor(const EpisodeConfig& c) {
  sim::LoadOptions load;
  load.physics_hz = c.physics_hz;
  return load;
}

sim::RendererOptions RendererOptionsFor(const EpisodeConfig& c) {
  sim::RendererOptions options;
  options.backend = c.backend;
  options.width = c.width;
  options.height = c.height;
  return options;
}

scenes::LabelOptions EpisodeLabelOptions() {
  scenes::LabelOptions options;
  options.keep_pixels = false;
  return options;
}

// The controller flies with the camera mount its calibration gave it, not the true one.
controller::VehicleParams BelievedParams(const controller::VehicleParams& params,
                                         const EpisodeConfig& c) {
  controller::VehicleParams believed = params;
  believed.T_body_camera =
      DrawCameraBelief(c.calibration, Eigen::Matrix3d::Identity(), params.T_body_camera, c.seed)
          .T_body_camera;
  return believed;
}

}  // namespace

// Everything one episode owns, built in this order under the setup lock, and the loop's state.
struct Episode::Impl {
  Impl(const EpisodeConfig& c, const EpisodeCallbacks* cb);
  // A frame still on the detection thread uses the detector and `result`: it ends first.
  ~Impl() {
    if (in_flight.valid()) in_flight.wait();
  }

  // The stages of one tick, in order (Step).
  controller::Observation Sense(double t);
  void TakeFrame(double t);  // render, label, camera effects, detect, record
  void Control(double t, controller::Observation* obs);
  void Physics(double t);
  void Judge();  // the truth checks, finished attempts, snapshots, progress and the end
  // The detector on the current frame: on a thread of its own when `pipelined`, else deferred
  // to its Collect.
  std::shared_future<DetectorOutput> StartDetection(bool pipelined);
  // Frame `f`'s boxes, waited for if the detection thread is still at them, and its records.
  void Collect(DetectedFrame* f);

  bool FrameDue(double t) const { return t >= result.frames / config.camera_hz - 1e-9; }

  const EpisodeConfig config;
  const EpisodeCallbacks* const callbacks;
  const scenes::SceneSpec spec;
  const scenes::SceneBundle bundle;
  const scenes::SceneInfo& info;
  const sim::WorldModel model;
  const sim::Vehicle vehicle;
  const controller::VehicleParams params;
  const controller::VehicleParams believed;
  sim::WorldState state;
  controller::Controller controller;
  RotorModel rotors;
  controller::OdometryErrorModel odometry;
  const std::unique_ptr<detector::Detector> detector;
  detector::OracleDetector* const oracle;  // `detector`, when it is the oracle
  WindProcess wind;
  ImuErrorModel imu;
  DetectionLatency<DetectedFrame> delivery;
  sim::Renderer renderer;
  const scenes::Labeler labeler;
  EpisodeJudge judge;
  EpisodeLog log;
  std::unique_ptr<EpisodeVideo> video;
  std::unique_ptr<GraspTrace> grasp_trace;
  ChaseCamera chase_camera;
  std::unique_ptr<FrameSampler> sampler;

  // The loop's state.
  EpisodeResult result;
  const double dt;
  long step = 0;  // physics steps taken
  sim::Frame frame, chase, segmentation;
  scenes::GroundTruth truth;
  std::vector<ffd::Detection> detections;
  DetectedFrame delivered;  // what the controller got last (obs.camera points in)
  std::shared_future<DetectorOutput> in_flight;  // the detector's frame (it takes one at a time)
  std::optional<Eigen::Matrix3d> believed_K;     // the calibration's intrinsics
  double latency_sum = 0;                        // ms
  double degradation_sum = 0;                    // of the odometry's error scale, over frames
  std::optional<double> settle_until;            // s, sim time the episode ends once finished
  double next_progress = 0;                      // s, sim time of the next progress report
  controller::MissionPhase last_phase = controller::MissionPhase::kIdle;
  EpisodeEnd end = EpisodeEnd::kTimeLimit;
  bool ended = false;
  struct {
    double time;
    Eigen::Vector3d position;             // m, the vehicle body origin
  } healthy{0, Eigen::Vector3d::Zero()};  // the last healthy step's
};

Episode::Impl::Impl(const EpisodeConfig& c, const EpisodeCallbacks* cb)
    : config(c),
      callbacks(cb),
      spec(SpecFor(c)),
      bundle(scenes::Generate(spec, c.seed)),
      info(bundle.info),
      model(scenes::Compile(bundle, LoadOptionsFor(c))),
      vehicle(sim::Vehicle::Find(model)),
      params(VehicleParamsFromSim(model, vehicle)),
      believed(BelievedParams(params, c)),
      state(model),
      controller(believed, ControllerConfigForScene(info, spec, c),  // checks the spawn index
                 StaticObstaclesFromScene(info)),
      rotors(c.rotors, c.seed),
      odometry(c.odometry, static_cast<unsigned>(scenes::DeriveSeed(c.seed, "odometry"))),
      detector(detector::MakeDetector(c.detector)),
      oracle(dynamic_cast<detector::OracleDetector*>(detector.get())),
      wind(c.wind, c.seed),
      imu(c.imu, scenes::DeriveSeed(c.seed, "imu_errors")),
      delivery(c.detection_latency, scenes::DeriveSeed(c.seed, "detection_latency")),
      renderer(model, RendererOptionsFor(c)),
      labeler(model, info, EpisodeLabelOptions()),
      judge(model, info),
      log(c.out_dir, c.log_frames),
      dt(model.timestep()) {
  result.seed = c.seed;
  result.scene = info.type;
  result.attachment_violations = FindFruitAttachments(model, info);
  result.detector = detector->name();
  result.detector_uses_ground_truth = detector->uses_ground_truth();
  // The vehicle at its spawn pose, hovering; sensors for the first observation.
  const scenes::SpawnPose& spawn = info.spawn[c.spawn];
  scenes::SetVehiclePose(model, &state, spawn.position + c.start_offset,
                         spawn.yaw + c.start_yaw_offset, 0);
  SetHoverStart(vehicle, params, &state);
  sim::Forward(&state);
  healthy = {state.time(), ReadTruth(vehicle, state).position};
  if (c.video) {
    video =
        std::make_unique<EpisodeVideo>((std::filesystem::path(c.out_dir) / "episode.mp4").string(),
                                       c.width, c.height, c.camera_hz);
    std::filesystem::create_directories(std::filesystem::path(c.out_dir) / "snapshots");
  }
  if (c.sample_frames > 0) sampler = std::make_unique<FrameSampler>(c.sample_frames);
  if (c.grasp_trace) {
    grasp_trace =
        std::make_unique<GraspTrace>(model, info, vehicle.root_body,
                                     (std::filesystem::path(c.out_dir) / "grasp.jsonl").string());
  }
}

// Odometry, IMU, arm and gripper, every tick.
controller::Observation Episode::Impl::Sense(double t) {
  StageTimer timer(&result.stages.control);
  controller::Observation obs;
  obs.time = t;
  const controller::RigidState truth_now = ReadTruth(vehicle, state);
  healthy = {state.time(), truth_now.position};  // Step ends on a fault before the next Sense
  obs.odometry = odometry.Apply(t, truth_now);
  obs.imu = MeasureImu(&imu, t, ReadImu(vehicle, state), dt);
  obs.arm_angles = ReadArm(vehicle, state);
  obs.gripper = ReadGripper(vehicle, state);
  return obs;
}

// A camera frame: rendered, labelled where ground truth is needed, through the camera's effects,
// then to the detector unless it is still busy, and into the records.
void Episode::Impl::TakeFrame(double t) {
  StageTimes& st = result.stages;
  const bool evaluate =
      config.ground_truth_every > 0 && result.frames % config.ground_truth_every == 0;
  const bool label = evaluate || oracle != nullptr;
  // The oracle detects from the ground truth, so it is labelled first; otherwise the
  // segmentation is rendered and labelled while the detector runs, off the loop's critical path.
  const bool label_first = oracle != nullptr;
  const sim::CameraSpec onboard = sim::CameraSpec::Named("onboard");
  {
    StageTimer timer(&st.render);
    renderer.Render(state, onboard,
                    sim::kRgb | sim::kDepth | (label_first ? sim::kSegmentation : 0u), &frame);
  }
  if (label_first) {
    StageTimer timer(&st.label);
    truth = labeler.Label(frame, state);
  }
  if (config.odometry.foliage_degradation) {
    // The VIO's view: foliage close to the camera leaves it fewer features to track.
    StageTimer timer(&st.effects);
    odometry.SetFeatureShare(controller::TrackableShare(frame.depth, config.odometry.feature_near,
                                                        config.odometry.feature_far));
    degradation_sum += odometry.degradation();
    if (odometry.degradation() > 1) ++result.odometry_degraded_frames;
    result.odometry_degradation_max =
        std::max(result.odometry_degradation_max, odometry.degradation());
  }
  // The camera's look on the RGB, then the detector starts (on its own thread when pipelined)
  // while the stereo model makes the depth from the frame as rendered.
  const auto index = static_cast<uint64_t>(result.frames);
  std::vector<unsigned char> rendered_rgb;
  {
    StageTimer timer(&st.effects);
    rendered_rgb = frame.rgb;
    PerturbFrame(config.sensor, OnboardCameraMotion(vehicle, state, frame, 1.0 / config.camera_hz),
                 scenes::DeriveSeed(config.seed, "sensor_noise", index), &frame);
  }
  // A frame the detector is still too busy for is dropped: no boxes, no AP, no log line.
  const bool pipelined = config.pipelined_detection && !sampler && !video;
  std::shared_future<DetectorOutput> output;
  if (delivery.Accepts(t)) output = StartDetection(pipelined);
  if (label && !label_first) {
    {
      StageTimer timer(&st.render);
      renderer.Render(state, onboard, sim::kSegmentation, &segmentation);
      frame.geom_id.swap(segmentation.geom_id);
      frame.body_id.swap(segmentation.body_id);
    }
    StageTimer timer(&st.label);
    truth = labeler.Label(frame, state);
  }
  {
    StageTimer timer(&st.effects);
    frame.depth = ApplyStereoDepth(frame.depth, rendered_rgb, frame.width(), frame.height(),
                                   frame.intrinsics.fx, config.depth,
                                   scenes::DeriveSeed(config.seed, "stereo_depth", index));
  }
  if (callbacks && callbacks->frame) callbacks->frame(frame);
  if (output.valid()) {
    // Drawn once, at the first frame (when the true K is known). Same seed, same draws: the
    // believed mount and these believed intrinsics are one calibration.
    if (!believed_K)
      believed_K = DrawCameraBelief(config.calibration, frame.intrinsics.K(), params.T_body_camera,
                                    config.seed)
                       .K;
    DetectedFrame taken;
    taken.output = std::move(output);
    taken.depth = frame.depth;
    taken.K = *believed_K;
    taken.index = result.frames;
    taken.time = t;
    taken.evaluate = evaluate;
    if (label) taken.truth = truth;
    taken.phase = controller::MissionPhaseName(controller.mission().phase());
    if (!pipelined) {
      Collect(&taken);
      detections = taken.detections;
    }
    delivery.Push(t, std::move(taken));
  }
  if (sampler) {
    StageTimer timer(&st.video);
    sampler->Offer(result.frames, t, frame, detections, label ? &truth : nullptr);
  }
  if (video) {
    StageTimer timer(&st.video);
    const controller::RigidState body = ReadTruth(vehicle, state);
    const Eigen::Vector3d x = body.orientation * Eigen::Vector3d::UnitX();
    renderer.Render(state, chase_camera.Follow(body.position, std::atan2(x.y(), x.x())), sim::kRgb,
                    &chase);
    std::ostringstream caption;
    caption.setf(std::ios::fixed);
    caption.precision(2);
    caption << result.scene << " seed " << config.seed << "  t " << t << " s  "
            << controller::MissionPhaseName(controller.mission().phase()) << "  attempts "
            << controller.mission().attempts().size() << "  " << result.detector;
    video->Add(chase, frame, detections, label ? &truth : nullptr, caption.str());
  }
  ++result.frames;
}

// Detections that reached the controller by now, with the depth and capture time of their frame
// (the controller places them with its pose at capture); then the command to the actuators.
void Episode::Impl::Control(double t, controller::Observation* obs) {
  double capture_time = 0;
  const bool arrived = delivery.Pop(t, &capture_time, &delivered);
  if (arrived) {
    Collect(&delivered);
    obs->camera.time = capture_time;
    obs->camera.width = frame.width();
    obs->camera.height = frame.height();
    obs->camera.depth = delivered.depth.data();
    obs->camera.K = delivered.K;
    obs->camera.T_body_camera = believed.T_body_camera;
    obs->detections = delivered.detections;
  }
  {
    StageTimer timer(&result.stages.control);
    controller::Command command = controller.Update(*obs);
    command.rotor_thrust = rotors.Deliver(command.rotor_thrust, dt);
    ApplyCommand(vehicle, command, &state);
  }
  if (arrived) {
    StageTimer timer(&result.stages.log);
    log.Frame(delivered.index, capture_time, t, delivered.detections,
              delivered.truth ? &*delivered.truth : nullptr, delivered.latency_ms, delivered.phase,
              &controller.last_boxes());
  }
}

std::shared_future<DetectorOutput> Episode::Impl::StartDetection(bool pipelined) {
  // The detector's previous frame must be done: one detector, one frame at a time.
  if (in_flight.valid()) {
    StageTimer timer(&result.stages.detect_wait);
    in_flight.wait();
  }
  std::vector<ffd::Detection> oracle_boxes;
  if (oracle) oracle_boxes = OracleBoxes(truth);
  in_flight = std::async(pipelined ? std::launch::async : std::launch::deferred,
                         [this, rgb = frame.rgb, w = frame.width(), h = frame.height(),
                          boxes = std::move(oracle_boxes)]() mutable {
                           StageTimer timer(&result.stages.detect);
                           if (oracle) oracle->SetGroundTruth(std::move(boxes));
                           DetectorOutput out;
                           out.detections = detector->Detect({rgb.data(), w, h, 0});
                           out.latency_ms = detector->last_latency_ms();
                           return out;
                         })
                  .share();
  return in_flight;
}

void Episode::Impl::Collect(DetectedFrame* f) {
  if (!f->output.valid()) return;  // collected already
  // Serial (deferred): the detector runs here, timed as `detect`; pipelined, the wait is timed.
  if (f->output.wait_for(std::chrono::seconds(0)) != std::future_status::deferred) {
    StageTimer timer(&result.stages.detect_wait);
    f->output.wait();
  }
  const DetectorOutput out = f->output.get();
  f->detections = out.detections;
  f->latency_ms = out.latency_ms;
  f->output = {};
  if (f->evaluate)
    result.evaluated_frames.push_back(EvaluatedFrame(f->index, f->time, *f->truth, f->detections));
  latency_sum += out.latency_ms;
  result.detector_latency_max_ms = std::max(result.detector_latency_max_ms, out.latency_ms);
}

// Wind on the airframe, one physics step.
void Episode::Impl::Physics(double t) {
  StageTimer timer(&result.stages.physics);
  const std::array<double, 3> force = wind.Force(t);
  sim::SetBodyForce(&state, vehicle.root_body, Eigen::Vector3d(force[0], force[1], force[2]));
  sim::Step(model, &state);
}

void Episode::Impl::Judge() {
  {
    StageTimer timer(&result.stages.judge);
    judge.AfterStep(state);
  }
  if (grasp_trace) grasp_trace->AfterStep(state, controller.mission().phase());
  // Attempts the mission finished this tick (only the first `targets` count).
  const controller::Mission& mission = controller.mission();
  while (judge.num_attempts() < std::min<int>(config.targets, mission.attempts().size())) {
    const AttemptRecord& a = judge.AddAttempt(mission.attempts()[judge.num_attempts()]);
    if (callbacks && callbacks->attempt) callbacks->attempt(a);
  }
  if (video && mission.phase() != last_phase) {
    last_phase = mission.phase();
    if (last_phase == controller::MissionPhase::kGrasp ||
        last_phase == controller::MissionPhase::kPull ||
        last_phase == controller::MissionPhase::kDrop) {
      StageTimer timer(&result.stages.video);
      char name[64];
      std::snprintf(name, sizeof(name), "t%07.2f_%s.png", state.time(),
                    controller::MissionPhaseName(last_phase));
      video->SaveLastFrame((std::filesystem::path(config.out_dir) / "snapshots" / name).string());
    }
  }
  if (callbacks && callbacks->progress && state.time() >= next_progress) {
    next_progress += 1.0;
    EpisodeProgress p;
    p.sim_time = state.time();
    p.wall_time = result.wall_time;
    p.frames = result.frames;
    p.attempts = judge.num_attempts();
    for (const controller::Attempt& a : mission.attempts()) {
      p.successes_so_far += a.outcome == controller::Outcome::kSuccess;
    }
    p.phase = controller::MissionPhaseName(mission.phase());
    callbacks->progress(p);
  }

  // The end: settle after the last attempt (or the mission's end), or the time limit.
  const bool finished =
      judge.num_attempts() >= config.targets || mission.phase() == controller::MissionPhase::kDone;
  if (finished && !settle_until) {
    settle_until = state.time() + config.settle_time;
    end = judge.num_attempts() >= config.targets ? EpisodeEnd::kTargetsDone
                                                 : EpisodeEnd::kMissionDone;
  }
  if (settle_until && state.time() >= *settle_until - 1e-9) ended = true;
  if (state.time() >= config.time_limit - 1e-9) {
    if (!settle_until) end = EpisodeEnd::kTimeLimit;
    ended = true;
  }
}

Episode::Episode(const EpisodeConfig& config, const EpisodeCallbacks* callbacks) {
  const Clock::time_point setup_start = Clock::now();
  Validate(config);
  std::lock_guard<std::mutex> lock(SetupMutex());
  impl_ = std::make_unique<Impl>(config, callbacks);
  impl_->result.setup_time = Since(setup_start);
}

Episode::~Episode() {
  std::lock_guard<std::mutex> lock(SetupMutex());  // the renderer's teardown, and the model's
  impl_.reset();
}

bool Episode::Step() {
  Impl& e = *impl_;
  if (e.ended) return false;
  const Clock::time_point start = Clock::now();
  const double t = e.step * e.dt;
  controller::Observation obs = e.Sense(t);
  if (e.FrameDue(t)) e.TakeFrame(t);
  e.Control(t, &obs);
  e.Physics(t);
  if (e.callbacks && e.callbacks->step)
    e.callbacks->step({e.state.time(), e.controller.mission().attempt_open(), &e.state});
  ++e.step;
  if (e.state.health().Diverged()) {
    e.end = EpisodeEnd::kDiverged;
    e.ended = true;
  } else {
    e.Judge();
  }
  e.result.wall_time += Since(start);
  return !e.ended;
}

EpisodeResult Episode::Finish() {
  Impl& e = *impl_;
  EpisodeResult& result = e.result;
  const controller::Mission& mission = e.controller.mission();
  // An attempt still under way at the time limit counts, as a timeout; one under way when the
  // simulation faulted is a sim_fault, never judged on the state MuJoCo reset.
  const bool faulted = e.end == EpisodeEnd::kDiverged;
  if ((e.end == EpisodeEnd::kTimeLimit || faulted) && mission.attempt_open() &&
      e.judge.num_attempts() < e.config.targets) {
    controller::Attempt open;
    open.track_id = mission.target_id();
    open.target = mission.target();
    open.start_time = mission.attempt_start();
    open.end_time = faulted ? e.healthy.time : e.state.time();
    open.outcome = faulted ? controller::Outcome::kSimFault : controller::Outcome::kTimeout;
    e.judge.AddAttempt(open);
  }
  // Frames still on their way at the end count for AP, as the serial loop counted them.
  double capture_time = 0;
  for (DetectedFrame f; e.delivery.Pop(std::numeric_limits<double>::infinity(), &capture_time, &f);)
    e.Collect(&f);
  result.attempts = e.judge.Judge(e.state, !faulted);
  for (const controller::Attempt& s : mission.skipped()) {
    EpisodeResult::Skipped k;
    k.track_id = s.track_id;
    k.time = s.start_time;
    k.target = s.target;
    k.fruit = e.judge.FruitAt(s.target);
    k.fruit_pickable = e.judge.Pickable(k.fruit);
    result.skipped_pickable += k.fruit_pickable;
    result.skipped.push_back(k);
  }
  result.skipped_unreachable = static_cast<int>(result.skipped.size());
  for (const controller::Attempt& a : mission.retried()) ++result.retried_outcomes[a.outcome];
  result.end = e.end;
  result.health = e.state.health();
  // After a fault MuJoCo has reset the state: the episode ends where it was last healthy.
  if (!faulted) e.healthy = {e.state.time(), ReadTruth(e.vehicle, e.state).position};
  result.sim_time = e.healthy.time;
  result.final_position = e.healthy.position;
  result.physics_steps = e.step;
  result.frames_dropped = static_cast<int>(e.delivery.dropped());
  const int detected = result.frames - result.frames_dropped;
  result.detector_latency_ms = detected > 0 ? e.latency_sum / detected : 0;
  if (result.frames > 0 && e.config.odometry.foliage_degradation)
    result.odometry_degradation_mean = e.degradation_sum / result.frames;
  result.detection_delay_ms = 1000 * e.delivery.mean_latency();
  for (const AttemptRecord& a : result.attempts) {
    result.successes += a.success;
    result.picked += a.picked;
    ++result.outcome_counts[a.outcome];
  }
  StageTimes& st = result.stages;
  if (e.sampler) {
    StageTimer timer(&st.video);
    e.sampler->Write(e.config.out_dir);
  }
  if (e.video) {
    StageTimer timer(&st.video);
    e.video->Finish();
  }
  {
    StageTimer timer(&st.log);
    for (const AttemptRecord& a : result.attempts) e.log.Attempt(a);
    e.log.Summary(result, e.config);
  }
  return result;
}

EpisodeResult RunEpisode(const EpisodeConfig& config, const EpisodeCallbacks* callbacks) {
  Episode episode(config, callbacks);
  while (episode.Step()) {
  }
  return episode.Finish();
}

std::vector<EpisodeResult> RunEpisodesInterleaved(const std::vector<EpisodeConfig>& configs) {
  std::vector<std::unique_ptr<Episode>> episodes;
  for (const EpisodeConfig& c : configs) episodes.push_back(std::make_unique<Episode>(c));
  for (bool any = true; any;) {
    any = false;
    for (auto& e : episodes) any = e->Step() || any;
  }
  std::vector<EpisodeResult> results;
  for (auto& e : episodes) results.push_back(e->Finish());
  return results;
}

}  // namespace ffd::eval
