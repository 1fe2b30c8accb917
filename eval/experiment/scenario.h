// The scenario: everything one headless run needs, as plain structs with in-class defaults and one
// versioned YAML mapping (`version: 1`). Every field is listed once in VisitScenario (scenario.cc)
// with its unit and range; the loader, the checker, `ffdtb check`'s output and docs/scenarios.md's
// table come from that list.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/config_fields.h"
#include "controller/odometry_error_model.h"
#include "eval/effects/calibration_error.h"
#include "eval/effects/detection_latency.h"
#include "eval/effects/imu_model.h"
#include "eval/effects/rotor_model.h"
#include "eval/effects/sensor_effects.h"
#include "eval/effects/stereo_depth.h"
#include "eval/effects/wind.h"
#include "eval/effects/world_effects.h"
#include "scenes/scene_spec.h"

namespace ffd::eval {

inline constexpr int64_t kScenarioVersion = 1;

struct SceneSection {
  std::string type = "orchard";        // orchard | farm (ignored for defaults when spec is set)
  std::string spec;                    // scene spec YAML, relative to the scenario file; "" none
  std::vector<std::string> overrides;  // "key.sub=value" scene spec overrides, applied in order
  int64_t seed = -1;                   // -1: the episode's seed (a new scene each episode)
};

struct VehicleStart {
  int64_t spawn = 0;                         // index into the scene's spawn poses
  std::array<double, 3> offset = {0, 0, 0};  // m, world, added to the spawn position
  double yaw_offset_deg = 0;                 // deg, added to the spawn yaw
};

struct DetectorSection {
  std::string name = "ffd";      // a registered detector
  std::string weights;           // safetensors file for ffd; "" = the shipped default
  double score_threshold = 0.3;  // detections below are dropped before the controller
  std::string config;            // detector config YAML; "" = the detector's defaults
};

// Realistic sensing (docs/sensing.md), on by default: `ideal: true` switches every part to ideal,
// and each part has its own `ideal` too.
struct SensingSection {
  bool ideal = false;
  StereoDepthParams depth;
  DetectionLatencyParams latency;
  ImuErrorParams imu;
  CalibrationErrorParams calibration;
  RotorModelParams rotors;
};

// The few controller::MissionParams a scenario may change.
struct ControllerSection {
  double approach_speed = 0.25;   // m/s, servo_speed
  double max_pull_force = 18.0;   // N, grasp/pull force limit
  double pull_timeout = 5.0;      // s
  double attempt_timeout = 60.0;  // s
  double min_track_score = 0.5;   // tracks below this mean score are not picked
  bool bearing_updates = true;    // boxes refused for their depth feed tracks as bearings
  bool visibility_misses = true;  // a track is missed only in frames where it should be seen
};

struct TaskSection {
  int64_t target_fruit = 3;  // fruit to pick; the episode ends after this many picks
  double time_limit = 120;   // s of simulated time per episode
};

struct EpisodesSection {
  std::vector<int64_t> seeds;  // explicit episode seeds; when empty, first + count
  int64_t first = 0;
  int64_t count = 1;
};

struct RecordSection {
  bool video = false;         // onboard video (MP4)
  int64_t sample_frames = 0;  // frames with boxes written as PNG, evenly spaced
  // episode_<seed>/frames.jsonl and attempts.jsonl: what the controller made of every box, for
  // `ffdtb why` (about 1.5 kB a camera frame, 4 MB a 90 s episode)
  bool diagnostics = false;
  // In-loop AP: camera frames 0, N, 2N, ... are labelled (a segmentation render each, about a
  // quarter more render time per labelled frame) and scored; 0: no in-loop AP.
  int64_t ground_truth_every = 3;
};

struct Scenario {
  int64_t version = kScenarioVersion;
  std::string name;  // "" = the file's stem; used for output names (sanitised)
  SceneSection scene;
  WorldEffects world;
  VehicleStart vehicle;
  DetectorSection detector;
  SensorEffectParams sensor;
  controller::OdometryErrorParams odometry;
  SensingSection sensing;
  WindParams wind;
  ControllerSection controller;
  TaskSection task;
  EpisodesSection episodes;
  RecordSection record;
};

// A scenario with everything it points to resolved: the scene spec after its file, overrides and
// world effects, the episode seeds as a list, paths made absolute.
struct ResolvedScenario {
  Scenario scenario;
  scenes::SceneSpec scene_spec;
  std::vector<uint64_t> seeds;
  std::string source;  // the file (or label) it came from
  std::string name;    // scenario.name or the file's stem

  // The scene seed of an episode: scene.seed when fixed, else the episode's seed.
  uint64_t SceneSeed(uint64_t episode_seed) const;
};

// Valid detector names: detector::RegisteredDetectors() where the detector library is built.
const std::vector<std::string>& ScenarioDetectorNames();

// The visitor over every field (for loaders and writers in eval/).
void VisitScenario(Scenario& s, FieldVisitor& v);
// The visitor over the detector section alone (detector-only sweeps list several).
void VisitDetectorSection(DetectorSection& s, FieldVisitor& v);

// Loads and resolves a scenario file; throws ConfigError naming file, line, key and valid values.
ResolvedScenario LoadScenario(const std::string& path);
// From YAML text (`name` stands for the file; relative paths resolve against `base_dir`).
ResolvedScenario ScenarioFromYaml(const std::string& yaml, const std::string& name,
                                  const std::string& base_dir = ".");
// From a parsed mapping (sweeps set axis values in it first).
ResolvedScenario ScenarioFromNode(const YAML::Node& root, const std::string& name,
                                  const std::string& base_dir);

// The resolved scenario as JSON: the scenario's fields, the resolved scene spec, the seeds, and the
// tool's versions; and as YAML (what `ffdtb check` prints).
nlohmann::json ResolvedScenarioToJson(const ResolvedScenario& r);
std::string ResolvedScenarioToYaml(const ResolvedScenario& r);
// Markdown table of every scenario field (docs/scenarios.md).
std::string ScenarioMarkdownTable();

// Versions written with results: the scenario format, the tool, the results schema.
nlohmann::json VersionsJson();

}  // namespace ffd::eval
