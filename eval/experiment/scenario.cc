#include "eval/experiment/scenario.h"

#include <filesystem>
#include <set>

#include "detector/detector_config.h"  // header-only: the inline config rule
#include "eval/experiment/output_paths.h"
#include "scenes/registry.h"
#include "scenes/seeds.h"

#ifdef FFDTB_HAVE_DETECTORS
#include "detector/registry.h"  // the detector names a scenario may use
#endif

#ifndef FFDTB_VERSION
#define FFDTB_VERSION "unknown"
#endif

namespace ffd::eval {
namespace {

namespace fs = std::filesystem;

const int64_t kSeedMax = static_cast<int64_t>(scenes::kEvaluationSeeds.end) - 1;

std::vector<std::string> FruitColors() {
  return {FruitColorChoices().begin(), FruitColorChoices().end()};
}

void Visit(SceneSection& s, FieldVisitor& v) {
  v.Text("type", s.type, {"farm", "orchard"}, "scene type, when no spec file is given");
  v.Text("spec", s.spec, {}, "scene spec YAML (docs/scenes.md), relative to this file");
  v.TextList("overrides", s.overrides, "scene spec overrides \"key.sub=value\", in order");
  v.Integer("seed", s.seed, -1, kSeedMax, "scene seed; -1 = each episode's seed");
}

void Visit(WorldEffects& s, FieldVisitor& v) {
  v.OptNumber("light_scale", s.light_scale, 0, 4, "x", "multiplies the sun / all farm lights");
  v.OptNumber("color_temperature_k", s.color_temperature_k, 1500, 15000, "K",
              "sun / main light colour temperature");
  v.OptNumber("sun_elevation_deg", s.sun_elevation_deg, 5, 90, "deg",
              "sun elevation above the horizon");
  v.OptNumber("sun_azimuth_deg", s.sun_azimuth_deg, -360, 360, "deg",
              "sun azimuth, counter-clockwise from +x");
  v.OptNumber("fruit_size_scale", s.fruit_size_scale, 0.3, 2, "x",
              "multiplies every fruit radius (result must fit the spec's radius ranges)");
  v.Text("fruit_color", s.fruit_color, FruitColors(), "fruit colour mix; scene = the spec's");
  v.OptNumber("leaf_density", s.leaf_density, 0, 4, "x", "leaves relative to default (occlusion)");
  v.OptNumber("distractor_scale", s.distractor_scale, 0, 10, "x",
              "multiplies fallen fruit, flowers and fruit-coloured spots");
}

void Visit(VehicleStart& s, FieldVisitor& v) {
  v.Integer("spawn", s.spawn, 0, 63, "index of the scene's spawn pose");
  v.Vec3("offset", s.offset, -5, 5, "m", "added to the spawn position (world)");
  v.Number("yaw_offset_deg", s.yaw_offset_deg, -180, 180, "deg", "added to the spawn yaw");
}

void Visit(DetectorSection& s, FieldVisitor& v) {
  v.Text("name", s.name, ScenarioDetectorNames(), "registered detector");
  v.Text("weights", s.weights, {}, "weights file (ffd), relative to this file; \"\" = shipped");
  v.Number("score_threshold", s.score_threshold, 0, 1, "", "detections below are dropped");
  v.Text("config", s.config, {}, "detector config YAML; \"\" = defaults");
}

void Visit(SensorEffectParams& s, FieldVisitor& v) {
  v.Boolean("ideal", s.ideal,
            "frames as rendered, without the camera look (eval/sensor_effects.h)");
  v.Number("exposure_ev", s.exposure_ev, -4, 4, "EV", "exposure change, x 2^ev linear");
  v.Number("gaussian_noise", s.gaussian_noise, 0, 50, "DN", "read noise standard deviation");
  v.Number("shot_noise_full_well", s.shot_noise_full_well, 0, 1e6, "e-",
           "electrons at full scale for Poisson shot noise; 0 = off");
  v.Boolean("motion_blur", s.motion_blur, "blur along the image motion of the frame interval");
  v.Number("shutter_fraction", s.shutter_fraction, 0, 1, "",
           "exposure time / frame interval (motion blur length)");
  v.Number("blur_depth", s.blur_depth, 0.2, 20, "m", "scene depth for blur from translation");
  int64_t quality = s.jpeg_quality;
  v.Integer("jpeg_quality", quality, 0, 100, "JPEG round trip quality; 0 = off");
  s.jpeg_quality = static_cast<int>(quality);
}

void Visit(controller::OdometryErrorParams& s, FieldVisitor& v) {
  v.Number("latency", s.latency, 0, 0.5, "s", "odometry delay");
  v.Number("position_noise", s.position_noise, 0, 0.5, "m", "white noise per axis");
  v.Number("position_bias", s.position_bias, 0, 0.5, "m", "per-seed constant offset (std)");
  v.Number("drift_rate", s.drift_rate, 0, 0.5, "m/sqrt(s)", "random-walk drift per axis");
  v.Number("velocity_noise", s.velocity_noise, 0, 1, "m/s", "white noise per axis");
  v.Number("attitude_noise", s.attitude_noise, 0, 0.2, "rad", "white noise per axis");
  v.Number("yaw_drift_rate", s.yaw_drift_rate, 0, 0.2, "rad/sqrt(s)", "yaw random walk");
  v.Number("rate_noise", s.rate_noise, 0, 1, "rad/s", "gyro-rate white noise per axis");
  v.Boolean("foliage_degradation", s.foliage_degradation,
            "errors grow as foliage leaves fewer trackable pixels (docs/sensing.md)");
  v.Number("feature_near", s.feature_near, 0, 5, "m", "nearer pixels are not trackable");
  v.Number("feature_far", s.feature_far, 0.1, 1000, "m", "farther pixels are not trackable");
  v.Number("nominal_feature_share", s.nominal_feature_share, 0.01, 1, "",
           "trackable share the noise figures assume");
  v.Number("max_degradation", s.max_degradation, 1, 100, "", "cap on the error scale");
}

void Visit(StereoDepthParams& s, FieldVisitor& v) {
  v.Boolean("ideal", s.ideal, "the rendered depth as it is");
  v.Number("baseline", s.baseline, 0.01, 0.5, "m", "stereo baseline");
  v.Number("focal_px", s.focal_px, 50, 5000, "px", "native focal length of the imagers");
  v.Number("subpixel_rms", s.subpixel_rms, 0, 2, "px", "disparity matching error");
  v.Number("correlated_share", s.correlated_share, 0, 1, "", "share of it smooth in space");
  v.Number("correlation_px", s.correlation_px, 1, 100, "px", "grid step of the smooth part");
  v.Number("subpixel_step", s.subpixel_step, 0, 1, "px", "disparity quantisation; 0 = off");
  v.Number("depth_unit", s.depth_unit, 0, 0.1, "m", "depth quantisation; 0 = off");
  v.Number("min_range", s.min_range, 0, 2, "m", "nearer: no depth");
  v.Number("max_range", s.max_range, 0.5, 100, "m", "farther: no depth");
  v.Number("edge_jump", s.edge_jump, 0.001, 10, "", "relative depth jump that makes an edge");
  v.Number("edge_hole_p", s.edge_hole_p, 0, 1, "", "chance an edge pixel has no depth");
  v.Number("dark_luma", s.dark_luma, 0, 1, "", "luma below which a surface is dark");
  v.Number("dark_hole_p", s.dark_hole_p, 0, 1, "", "chance a dark pixel has no depth");
  v.Number("saturated_luma", s.saturated_luma, 0, 1, "", "luma above which a pixel is saturated");
  v.Number("saturated_hole_p", s.saturated_hole_p, 0, 1, "", "chance a saturated pixel has none");
}

void Visit(DetectionLatencyParams& s, FieldVisitor& v) {
  v.Boolean("ideal", s.ideal, "boxes reach the controller in their frame's own tick");
  v.Number("inference", s.inference, 0, 1, "s", "detector time per frame on the vehicle");
  v.Number("jitter", s.jitter, 0, 0.5, "s", "standard deviation of the inference time");
  v.Number("transfer", s.transfer, 0, 0.5, "s", "frame to the detector and boxes back");
}

void Visit(ImuErrorParams& s, FieldVisitor& v) {
  v.Boolean("ideal", s.ideal, "the simulator's exact IMU readings");
  v.Number("gyro_noise_density", s.gyro_noise_density, 0, 0.1, "rad/s/sqrt(Hz)", "white noise");
  v.Number("gyro_bias_sigma", s.gyro_bias_sigma, 0, 1, "rad/s", "initial bias per axis (std)");
  v.Number("gyro_bias_walk", s.gyro_bias_walk, 0, 0.1, "rad/s^2/sqrt(Hz)", "bias random walk");
  v.Number("accel_noise_density", s.accel_noise_density, 0, 1, "m/s^2/sqrt(Hz)", "white noise");
  v.Number("accel_bias_sigma", s.accel_bias_sigma, 0, 5, "m/s^2", "initial bias per axis (std)");
  v.Number("accel_bias_walk", s.accel_bias_walk, 0, 1, "m/s^3/sqrt(Hz)", "bias random walk");
  v.Number("vibration_accel", s.vibration_accel, 0, 50, "m/s^2", "rotor vibration amplitude");
  v.Number("vibration_gyro", s.vibration_gyro, 0, 5, "rad/s", "rotor vibration amplitude");
  v.Number("vibration_hz", s.vibration_hz, 1, 1000, "Hz", "rotor vibration frequency");
}

void Visit(CalibrationErrorParams& s, FieldVisitor& v) {
  v.Boolean("ideal", s.ideal, "the controller knows the true camera");
  v.Number("focal_rel_sigma", s.focal_rel_sigma, 0, 0.1, "", "focal length error (relative std)");
  v.Number("principal_px_sigma", s.principal_px_sigma, 0, 20, "px", "principal point error (std)");
  v.Number("mount_angle_sigma", s.mount_angle_sigma, 0, 0.2, "rad", "camera mount angle error");
  v.Number("mount_offset_sigma", s.mount_offset_sigma, 0, 0.1, "m", "camera mount offset error");
}

void Visit(RotorModelParams& s, FieldVisitor& v) {
  v.Boolean("ideal", s.ideal, "every rotor delivers its command exactly");
  v.Number("thrust_spread", s.thrust_spread, 0, 0.29, "", "per-rotor efficiency (relative std)");
  v.Number("cell_full", s.cell_full, 1, 10, "V", "cell voltage when full");
  v.Number("cell_empty", s.cell_empty, 1, 10, "V", "cell voltage at the end of the usable range");
  int64_t cells = s.cells;
  v.Integer("cells", cells, 1, 24, "cells in series");
  s.cells = static_cast<int>(cells);
  v.Number("capacity_ah", s.capacity_ah, 0.1, 100, "A h", "battery capacity");
  v.Number("internal_resistance", s.internal_resistance, 0, 1, "Ohm", "pack resistance (sag)");
  v.Number("start_charge", s.start_charge, 0.05, 1, "", "state of charge at take-off");
  v.Number("specific_thrust", s.specific_thrust, 0.01, 1, "N/W", "thrust per electric watt");
}

void Visit(SensingSection& s, FieldVisitor& v) {
  v.Boolean("ideal", s.ideal,
            "every part below ideal (perfect depth, no latency, exact IMU, true calibration, "
            "ideal rotors)");
  v.Section("depth", "", [&](FieldVisitor& c) { Visit(s.depth, c); });
  v.Section("latency", "", [&](FieldVisitor& c) { Visit(s.latency, c); });
  v.Section("imu", "", [&](FieldVisitor& c) { Visit(s.imu, c); });
  v.Section("calibration", "", [&](FieldVisitor& c) { Visit(s.calibration, c); });
  v.Section("rotors", "", [&](FieldVisitor& c) { Visit(s.rotors, c); });
}

void Visit(WindParams& s, FieldVisitor& v) {
  v.Number("mean_speed", s.mean_speed, 0, 20, "m/s", "steady wind speed");
  v.Number("direction_deg", s.direction_deg, -360, 360, "deg",
           "where the wind blows towards, counter-clockwise from +x");
  v.Number("turbulence", s.turbulence, 0, 10, "m/s", "turbulence std per horizontal axis");
  v.Number("turbulence_time", s.turbulence_time, 0.05, 60, "s", "turbulence correlation time");
  v.Number("gust_rate", s.gust_rate, 0, 10, "1/s", "mean arrivals of discrete gusts");
  v.Number("gust_speed", s.gust_speed, 0, 30, "m/s", "peak gust speed");
  v.Number("gust_duration", s.gust_duration, 0.1, 20, "s", "duration of one gust");
  v.Number("drag_area", s.drag_area, 0, 2, "m^2", "Cd x A of the vehicle");
  v.Number("air_density", s.air_density, 0.5, 1.5, "kg/m^3", "air density");
}

void Visit(ControllerSection& s, FieldVisitor& v) {
  v.Number("approach_speed", s.approach_speed, 0.02, 2, "m/s", "visual-servo approach speed");
  v.Number("max_pull_force", s.max_pull_force, 1, 50, "N", "sustained pull above aborts");
  v.Number("pull_timeout", s.pull_timeout, 0.5, 60, "s", "pull time limit");
  v.Number("attempt_timeout", s.attempt_timeout, 5, 600, "s", "one attempt's time limit");
  v.Number("min_track_score", s.min_track_score, 0, 1, "", "tracks below are not picked");
  v.Boolean("bearing_updates", s.bearing_updates,
            "boxes refused for their depth still update the tracks as bearings (rays)");
  v.Boolean("visibility_misses", s.visibility_misses,
            "a track is missed only in frames where its fruit should be seen (in view, not "
            "hidden by something nearer)");
}

void Visit(TaskSection& s, FieldVisitor& v) {
  v.Integer("target_fruit", s.target_fruit, 1, 100, "fruit to pick per episode");
  v.Number("time_limit", s.time_limit, 1, 3600, "s", "simulated time per episode");
}

void Visit(EpisodesSection& s, FieldVisitor& v) {
  v.IntegerList("seeds", s.seeds, 0, kSeedMax, "explicit episode seeds (else first + count)");
  v.Integer("first", s.first, 0, kSeedMax, "first episode seed");
  v.Integer("count", s.count, 1, 100000, "episodes, seeds first .. first + count - 1");
}

void Visit(RecordSection& s, FieldVisitor& v) {
  v.Boolean("video", s.video,
            "ffdtb run: episode_<seed>/episode.mp4 (chase camera beside the onboard view with "
            "boxes) and snapshots/");
  v.Integer("sample_frames", s.sample_frames, 0, 100,
            "ffdtb run: episode_<seed>/sample_<frame>.png, onboard frames with boxes evenly "
            "spaced over the episode");
  v.Boolean("diagnostics", s.diagnostics,
            "ffdtb run: episode_<seed>/frames.jsonl and attempts.jsonl, each box's fate in the "
            "controller (ffdtb why)");
  v.Integer("ground_truth_every", s.ground_truth_every, 0, 1000,
            "in-loop AP: label every Nth camera frame (a segmentation render each); 0 = off");
}

std::string ResolvePath(const std::string& path, const std::string& base_dir) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  return (fs::path(base_dir) / path).lexically_normal().string();
}

// The line of a node under `root` by dotted path, for errors found after loading.
std::string WhereKey(const YAML::Node& root, const std::string& file,
                     std::initializer_list<const char*> path) {
  std::vector<YAML::Node> chain = {root};  // const lookups only: nothing is inserted
  for (const char* key : path) {
    const YAML::Node& cur = chain.back();
    if (!cur.IsMap()) return Where(file, cur);
    const YAML::Node next = cur[key];
    if (!next) return Where(file, cur);
    chain.push_back(next);
  }
  return Where(file, chain.back());
}

scenes::SceneSpec ResolveScene(const Scenario& s, const YAML::Node& root, const std::string& file,
                               const std::string& base_dir) {
  scenes::SceneSpec spec;
  try {
    if (!s.scene.spec.empty()) {
      spec = scenes::LoadSceneSpec(ResolvePath(s.scene.spec, base_dir));
      const bool type_given = root["scene"] && root["scene"]["type"];
      if (type_given && spec.type != s.scene.type)
        throw ConfigError(WhereKey(root, file, {"scene", "type"}) + ": scene.type: '" +
                          s.scene.type + "' contradicts the spec file's type '" + spec.type +
                          "'; leave scene.type out when scene.spec is set");
    } else {
      spec = scenes::DefaultSpec(s.scene.type);
    }
  } catch (const scenes::SpecError& e) {
    throw ConfigError(WhereKey(root, file, {"scene", "spec"}) + ": scene.spec: " + e.what());
  }
  for (size_t i = 0; i < s.scene.overrides.size(); ++i) {
    try {
      scenes::ApplyOverride(&spec, s.scene.overrides[i]);
    } catch (const scenes::SpecError& e) {
      throw ConfigError(Where(file, root["scene"]["overrides"][i]) + ": scene.overrides[" +
                        std::to_string(i) + "]: " + e.what());
    }
  }
  ApplyWorldEffects(s.world, &spec, WhereKey(root, file, {"world"}) + ": world");
  return spec;
}

}  // namespace

const std::vector<std::string>& ScenarioDetectorNames() {
#ifdef FFDTB_HAVE_DETECTORS
  static const std::vector<std::string> kNames = detector::RegisteredDetectors();
#else  // a build without the detector library can still check scenarios
  static const std::vector<std::string> kNames = {"color", "ffd", "onnx", "oracle"};
#endif
  return kNames;
}

void VisitScenario(Scenario& s, FieldVisitor& v) {
  v.Integer("version", s.version, kScenarioVersion, kScenarioVersion, "scenario format version");
  v.Text("name", s.name, {}, "scenario name for outputs; \"\" = the file's stem");
  v.Section("scene", "", [&](FieldVisitor& c) { Visit(s.scene, c); });
  v.Section("world", "", [&](FieldVisitor& c) { Visit(s.world, c); });
  v.Section("vehicle", "", [&](FieldVisitor& c) { Visit(s.vehicle, c); });
  v.Section("detector", "", [&](FieldVisitor& c) { Visit(s.detector, c); });
  v.Section("sensor", "", [&](FieldVisitor& c) { Visit(s.sensor, c); });
  v.Section("odometry", "", [&](FieldVisitor& c) { Visit(s.odometry, c); });
  v.Section("sensing", "", [&](FieldVisitor& c) { Visit(s.sensing, c); });
  v.Section("wind", "", [&](FieldVisitor& c) { Visit(s.wind, c); });
  v.Section("controller", "", [&](FieldVisitor& c) { Visit(s.controller, c); });
  v.Section("task", "", [&](FieldVisitor& c) { Visit(s.task, c); });
  v.Section("episodes", "", [&](FieldVisitor& c) { Visit(s.episodes, c); });
  v.Section("record", "", [&](FieldVisitor& c) { Visit(s.record, c); });
}

uint64_t ResolvedScenario::SceneSeed(uint64_t episode_seed) const {
  return scenario.scene.seed >= 0 ? static_cast<uint64_t>(scenario.scene.seed) : episode_seed;
}

void VisitDetectorSection(DetectorSection& s, FieldVisitor& v) { Visit(s, v); }

ResolvedScenario ScenarioFromNode(const YAML::Node& root, const std::string& file,
                                  const std::string& base_dir) {
  if (!root.IsMap()) throw ConfigError(file + ": a scenario must be a YAML mapping");
  if (!root["version"])
    throw ConfigError(file +
                      ": version: missing; expected version: " + std::to_string(kScenarioVersion));
  ResolvedScenario r;
  r.source = file;
  Scenario& s = r.scenario;
  LoadFields(root, file, "", [&](FieldVisitor& v) { VisitScenario(s, v); });
  const YAML::Node episodes = root["episodes"];
  if (!s.episodes.seeds.empty() && episodes && (episodes["first"] || episodes["count"]))
    throw ConfigError(Where(file, episodes) +
                      ": episodes: give either seeds or first + count, not both");
  if (s.odometry.feature_near >= s.odometry.feature_far)
    throw ConfigError(WhereKey(root, file, {"odometry"}) + ": odometry.feature_near (" +
                      FormatNumber(s.odometry.feature_near) +
                      " m) must be below odometry.feature_far (" +
                      FormatNumber(s.odometry.feature_far) + " m)");
  s.scene.spec = ResolvePath(s.scene.spec, base_dir);
  s.detector.weights = ResolvePath(s.detector.weights, base_dir);
  if (!detector::IsInlineDetectorConfig(s.detector.config))
    s.detector.config = ResolvePath(s.detector.config, base_dir);
  r.scene_spec = ResolveScene(s, root, file, base_dir);
  if (!s.episodes.seeds.empty()) {
    std::set<int64_t> seen;
    for (size_t i = 0; i < s.episodes.seeds.size(); ++i)
      if (!seen.insert(s.episodes.seeds[i]).second)
        throw ConfigError(Where(file, root["episodes"]["seeds"][i]) +
                          ": episodes.seeds: " + std::to_string(s.episodes.seeds[i]) +
                          " is listed twice (each seed is one episode)");
    r.seeds.assign(s.episodes.seeds.begin(), s.episodes.seeds.end());
  } else {
    if (s.episodes.first + s.episodes.count - 1 > kSeedMax)
      throw ConfigError(WhereKey(root, file, {"episodes"}) + ": episodes: first + count - 1 = " +
                        std::to_string(s.episodes.first + s.episodes.count - 1) +
                        " exceeds the evaluation seed range [0, " + std::to_string(kSeedMax) + "]");
    for (int64_t i = 0; i < s.episodes.count; ++i) r.seeds.push_back(s.episodes.first + i);
  }
  if (!s.name.empty()) {
    try {
      CheckName(s.name, "name");
    } catch (const std::invalid_argument& e) {
      throw ConfigError(WhereKey(root, file, {"name"}) + ": " + e.what());
    }
  }
  r.name = s.name.empty() ? fs::path(file).stem().string() : s.name;
  return r;
}

ResolvedScenario ScenarioFromYaml(const std::string& yaml, const std::string& name,
                                  const std::string& base_dir) {
  return ScenarioFromNode(ParseYaml(yaml, name), name, base_dir);
}

ResolvedScenario LoadScenario(const std::string& path) {
  const std::string dir = fs::path(path).parent_path().string();
  return ScenarioFromNode(ParseYamlFile(path), path, dir.empty() ? "." : dir);
}

nlohmann::json VersionsJson() {
  return {{"scenario_format", kScenarioVersion}, {"ffdtb", FFDTB_VERSION}, {"results_schema", 1}};
}

// The scenario's fields; first + count are left out when explicit seeds are given, so the printed
// form loads back (the loader rejects both at once).
nlohmann::json ScenarioFieldsJson(const Scenario& s) {
  Scenario copy = s;
  nlohmann::json j = FieldsToJson([&](FieldVisitor& v) { VisitScenario(copy, v); });
  if (!s.episodes.seeds.empty()) {
    j["episodes"].erase("first");
    j["episodes"].erase("count");
  } else {
    j["episodes"].erase("seeds");
  }
  return j;
}

nlohmann::json ResolvedScenarioToJson(const ResolvedScenario& r) {
  nlohmann::json j = ScenarioFieldsJson(r.scenario);
  j["name"] = r.name;
  j["source"] = r.source;
  j["resolved"] = {{"scene_spec", nlohmann::json::parse(scenes::SceneSpecToJson(r.scene_spec))},
                   {"seeds", r.seeds},
                   {"scene_seeds", nlohmann::json::array()}};
  for (uint64_t seed : r.seeds) j["resolved"]["scene_seeds"].push_back(r.SceneSeed(seed));
  j["versions"] = VersionsJson();
  return j;
}

std::string ResolvedScenarioToYaml(const ResolvedScenario& r) {
  std::string out = JsonToYaml(ScenarioFieldsJson(r.scenario));
  out += "# resolved scene spec (scene file, overrides, world effects)\n";
  nlohmann::json scene;
  scene["resolved_scene"] = nlohmann::json::parse(scenes::SceneSpecToJson(r.scene_spec));
  out += JsonToYaml(scene);
  out += "resolved_seeds: [";
  for (size_t i = 0; i < r.seeds.size(); ++i) out += (i ? ", " : "") + std::to_string(r.seeds[i]);
  out += "]\n";
  return out;
}

std::string ScenarioMarkdownTable() {
  Scenario s;
  return "| key | default | range | unit | meaning |\n|---|---|---|---|---|\n" +
         FieldsMarkdownRows([&](FieldVisitor& v) { VisitScenario(s, v); });
}

}  // namespace ffd::eval
