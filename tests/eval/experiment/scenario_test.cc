#include "eval/experiment/scenario.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "common/file_io.h"
#include "eval/effects/world_effects.h"

#ifdef FFDTB_HAVE_DETECTORS
#include "detector/registry.h"
#include "ffdtb/source_dir.h"
#endif

namespace ffd::eval {
namespace {

namespace fs = std::filesystem;

const std::string kAssets = FFDTB_SOURCE_DIR "/assets/scenarios";

// The message of the ConfigError `yaml` raises, "" if none.
std::string ErrorOf(const std::string& yaml) {
  try {
    ScenarioFromYaml(yaml, "s.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioTest, ShippedScenariosLoad) {
  int n = 0;
  for (const auto& dir : {kAssets, kAssets + "/ci", kAssets + "/sensing", kAssets + "/bench"})
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.path().extension() != ".yaml") continue;
      SCOPED_TRACE(entry.path().string());
      const ResolvedScenario r = LoadScenario(entry.path().string());
      EXPECT_FALSE(r.seeds.empty());
      EXPECT_FALSE(r.name.empty());
      ++n;
    }
  EXPECT_GE(n, 4);
}

TEST(ScenarioTest, DefaultsWhenOnlyVersionGiven) {
  const ResolvedScenario r = ScenarioFromYaml("version: 1\n", "plain.yaml");
  EXPECT_EQ(r.name, "plain");
  EXPECT_EQ(r.scene_spec.type, "orchard");
  EXPECT_EQ(r.seeds, std::vector<uint64_t>{0});
  EXPECT_EQ(r.SceneSeed(42), 42u);  // scene.seed -1: a new scene per episode
  EXPECT_EQ(r.scenario.detector.name, "ffd");
}

TEST(ScenarioTest, MissingVersionIsAnError) {
  EXPECT_NE(ErrorOf("name: x\n").find("version: missing"), std::string::npos);
  EXPECT_NE(ErrorOf("version: 2\n").find("s.yaml:1: version: 2 is out of range; valid: [1, 1]"),
            std::string::npos);
}

TEST(ScenarioTest, UnknownKeyNamesFileLineAndValidKeys) {
  const std::string e = ErrorOf("version: 1\nsensor:\n  gaussian_nois: 3\n");
  EXPECT_NE(e.find("s.yaml:3: unknown key 'sensor.gaussian_nois'"), std::string::npos) << e;
  EXPECT_NE(e.find("gaussian_noise"), std::string::npos) << e;
}

TEST(ScenarioTest, WrongTypeAndRangeNameKeyAndValidRange) {
  std::string e = ErrorOf("version: 1\ntask:\n  time_limit: soon\n");
  EXPECT_NE(e.find("s.yaml:3: task.time_limit: expected a number, got 'soon'"), std::string::npos)
      << e;
  e = ErrorOf("version: 1\nsensor: {jpeg_quality: 101}\n");
  EXPECT_NE(e.find("s.yaml:2: sensor.jpeg_quality: 101 is out of range; valid: [0, 100]"),
            std::string::npos)
      << e;
  e = ErrorOf("version: 1\ndetector: {name: yolo}\n");
  EXPECT_NE(e.find("detector.name: 'yolo' is not valid; choices: color, ffd, onnx, oracle"),
            std::string::npos)
      << e;
  e = ErrorOf("version: 1\nvehicle: {offset: [0, 0]}\n");
  EXPECT_NE(e.find("vehicle.offset: expected [x, y, z], each in [-5, 5] m"), std::string::npos)
      << e;
}

// Every registered detector is a scenario's to choose, any ONNX model included.
TEST(ScenarioTest, AcceptsEveryRegisteredDetector) {
  for (const std::string& name : ScenarioDetectorNames()) {
    const ResolvedScenario r =
        ScenarioFromYaml("version: 1\ndetector: {name: " + name +
                             ", weights: model.onnx, config: \"layout=yolov8\"}\n",
                         "s.yaml");
    EXPECT_EQ(r.scenario.detector.name, name);
  }
#ifdef FFDTB_HAVE_DETECTORS
  EXPECT_EQ(ScenarioDetectorNames(), detector::RegisteredDetectors());
#endif
  EXPECT_NE(std::find(ScenarioDetectorNames().begin(), ScenarioDetectorNames().end(), "onnx"),
            ScenarioDetectorNames().end());
}

TEST(ScenarioTest, SeedsAsListOrFirstAndCountButNotBoth) {
  EXPECT_EQ(ScenarioFromYaml("version: 1\nepisodes: {seeds: [5, 3]}\n", "a").seeds,
            (std::vector<uint64_t>{5, 3}));
  EXPECT_EQ(ScenarioFromYaml("version: 1\nepisodes: {first: 10, count: 3}\n", "a").seeds,
            (std::vector<uint64_t>{10, 11, 12}));
  EXPECT_NE(ErrorOf("version: 1\nepisodes: {seeds: [1], count: 2}\n").find("not both"),
            std::string::npos);
  EXPECT_NE(ErrorOf("version: 1\nepisodes: {first: 999999, count: 2}\n").find("seed range"),
            std::string::npos);
}

TEST(ScenarioTest, FixedSceneSeed) {
  const ResolvedScenario r = ScenarioFromYaml("version: 1\nscene: {seed: 7}\n", "a");
  EXPECT_EQ(r.SceneSeed(0), 7u);
  EXPECT_EQ(r.SceneSeed(3), 7u);
}

TEST(ScenarioTest, OverridesApplyInOrderAndBadOnesNameTheirLine) {
  const ResolvedScenario r = ScenarioFromYaml(
      "version: 1\nscene:\n  type: farm\n  overrides: [farm.tiers=1, farm.tiers=2]\n", "a");
  EXPECT_EQ(r.scene_spec.type, "farm");
  EXPECT_EQ(r.scene_spec.farm.tiers, 2);
  const std::string e = ErrorOf(
      "version: 1\nscene:\n  overrides:\n    - fruit.radius_mean=0.03\n    - fruit.bogus=1\n");
  EXPECT_NE(e.find("s.yaml:5: scene.overrides[1]"), std::string::npos) << e;
  EXPECT_NE(e.find("bogus"), std::string::npos) << e;
}

TEST(ScenarioTest, SpecFileResolvesRelativeToTheScenario) {
  const fs::path dir = fs::temp_directory_path() / "ffdtb_scenario_spec";
  fs::create_directories(dir);
  WriteFileAtomic((dir / "spec.yaml").string(), "version: 1\ntype: farm\nfarm: {tiers: 2}\n");
  WriteFileAtomic((dir / "s.yaml").string(), "version: 1\nscene: {spec: spec.yaml}\n");
  const ResolvedScenario r = LoadScenario((dir / "s.yaml").string());
  EXPECT_EQ(r.scene_spec.type, "farm");
  EXPECT_EQ(r.scene_spec.farm.tiers, 2);
  // An explicit type that contradicts the spec file is an error, not silently ignored.
  WriteFileAtomic((dir / "t.yaml").string(),
                  "version: 1\nscene:\n  spec: spec.yaml\n  type: orchard\n");
  try {
    LoadScenario((dir / "t.yaml").string());
    FAIL() << "expected an error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("t.yaml:4: scene.type: 'orchard' contradicts"),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

TEST(ScenarioTest, WorldEffectsEditTheSceneSpec) {
  const ResolvedScenario base = ScenarioFromYaml("version: 1\n", "a");
  const ResolvedScenario r = ScenarioFromYaml(
      "version: 1\nworld: {light_scale: 0.5, color_temperature_k: 3000, sun_elevation_deg: 20, "
      "fruit_size_scale: 0.8, fruit_color: red, leaf_density: 2, distractor_scale: 0}\n",
      "a");
  EXPECT_DOUBLE_EQ(r.scene_spec.lighting.sun_intensity,
                   0.5 * base.scene_spec.lighting.sun_intensity);
  EXPECT_EQ(r.scene_spec.lighting.sun_color, ColorTemperatureToRgb(3000));
  EXPECT_DOUBLE_EQ(r.scene_spec.lighting.sun_elevation_deg, 20);
  EXPECT_DOUBLE_EQ(r.scene_spec.fruit.radius_mean, 0.8 * base.scene_spec.fruit.radius_mean);
  EXPECT_EQ(r.scene_spec.fruit.yellow_weight, 0);
  EXPECT_EQ(r.scene_spec.orchard.leaf_density, 2);
  EXPECT_EQ(r.scene_spec.distractors.flowers_per_plant, 0);
  // A scale that pushes a radius out of the spec's range says so.
  const std::string e = ErrorOf(
      "version: 1\nscene: {overrides: [fruit.radius_max=0.07]}\nworld: {fruit_size_scale: 2}\n");
  EXPECT_NE(e.find("radius_max"), std::string::npos) << e;
  EXPECT_NE(e.find("world effects"), std::string::npos) << e;
}

TEST(ScenarioTest, ColorTemperatureIsWarmBelowAndCoolAboveDaylight) {
  const auto warm = ColorTemperatureToRgb(2500), day = ColorTemperatureToRgb(6600),
             cool = ColorTemperatureToRgb(12000);
  EXPECT_DOUBLE_EQ(warm[0], 1.0);
  EXPECT_LT(warm[2], 0.5);                  // a candle-like light has little blue
  for (double c : day) EXPECT_GT(c, 0.95);  // 6600 K is about white in this fit
  EXPECT_DOUBLE_EQ(cool[2], 1.0);
  EXPECT_LT(cool[0], 0.9);
}

TEST(ScenarioTest, ResolvedFormsCarrySeedsSceneAndVersions) {
  const ResolvedScenario r =
      ScenarioFromYaml("version: 1\nname: n\nepisodes: {seeds: [4, 2]}\n", "a");
  const nlohmann::json j = ResolvedScenarioToJson(r);
  EXPECT_EQ(j["resolved"]["seeds"], nlohmann::json({4, 2}));
  EXPECT_EQ(j["resolved"]["scene_spec"]["type"], "orchard");
  EXPECT_EQ(j["versions"]["scenario_format"], 1);
  EXPECT_TRUE(j["world"]["light_scale"].is_null());
  const std::string yaml = ResolvedScenarioToYaml(r);
  EXPECT_NE(yaml.find("resolved_seeds: [4, 2]"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("resolved_scene:"), std::string::npos);
  // The printed form loads back to the same scenario (minus the resolved_* extras).
  YAML::Node node = YAML::Load(yaml);
  node.remove("resolved_scene");
  node.remove("resolved_seeds");
  const ResolvedScenario again = ScenarioFromNode(node, "again", ".");
  EXPECT_EQ(ResolvedScenarioToJson(again)["resolved"], j["resolved"]);
}

TEST(ScenarioTest, DocsTableIsGeneratedFromTheCode) {
  const std::string docs = ReadFile(FFDTB_SOURCE_DIR "/docs/scenarios.md");
  EXPECT_NE(docs.find(ScenarioMarkdownTable()), std::string::npos)
      << "docs/scenarios.md is out of date; paste `ffdtb check --keys`";
}

// detector.config is inline pairs when it holds '=' (detector/detector_config.h), else a file
// relative to the scenario: only the file is resolved.
TEST(ScenarioTest, InlineDetectorConfigIsKeptAndAConfigFileIsResolved) {
  const ResolvedScenario inline_config = ScenarioFromYaml(
      "version: 1\ndetector: {name: oracle, config: \"recall=0.5\"}\n", "i.yaml", "/some/dir");
  EXPECT_EQ(inline_config.scenario.detector.config, "recall=0.5");
  const ResolvedScenario file_config = ScenarioFromYaml(
      "version: 1\ndetector: {name: oracle, config: oracle.cfg}\n", "f.yaml", "/some/dir");
  EXPECT_EQ(file_config.scenario.detector.config, "/some/dir/oracle.cfg");
}

// yaml-cpp keeps both entries of a repeated key and a lookup sees one: refused, with the line.
TEST(ScenarioTest, AnOdometryFeatureRangeThatIsEmptyIsRefused) {
  try {
    ScenarioFromYaml("version: 1\nodometry:\n  feature_near: 2\n  feature_far: 1\n", "odo.yaml");
    FAIL() << "accepted feature_near above feature_far";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "odo.yaml:3: odometry.feature_near (2 m) must be below odometry.feature_far (1 m)");
  }
}

TEST(ScenarioTest, ADuplicateKeyIsRefusedWithItsLine) {
  try {
    ScenarioFromYaml("version: 1\ntask:\n  time_limit: 5\n  time_limit: 500\n", "dup.yaml");
    FAIL() << "accepted a duplicate key";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "dup.yaml:4: key 'time_limit' given twice");
  }
  EXPECT_THROW(ScenarioFromYaml("version: 1\nversion: 1\n", "dup.yaml"), ConfigError);
}

}  // namespace
}  // namespace ffd::eval
