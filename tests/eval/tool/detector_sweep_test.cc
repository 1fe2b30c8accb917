// Detector-only sweeps (eval/experiment/sweep.h, `detectors:`): the format's checks, and the runner
// and merge with a fake DetectorSetFn (no rendering): rows per (point, detector), curves, shards,
// -j, resume. The rendered path runs in cli_detector_sweep_test.cc.
#include <gtest/gtest.h>

#include <filesystem>

#include "common/file_io.h"
#include "eval/experiment/output_paths.h"
#include "eval/experiment/sweep.h"
#include "tests/eval/tool/sweep_test_util.h"

namespace ffd::eval {
namespace {

namespace fs = std::filesystem;

using testing::Column;
using testing::ParseCsv;

class DetectorSweepTest : public testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    WriteFileAtomic((dir_ / "base.yaml").string(),
                    "version: 1\nname: base\nscene: {type: orchard}\nepisodes: {count: 3}\n");
  }
  SweepPlan Plan(const std::string& yaml) {
    return SweepFromYaml(yaml, "sweep.yaml", dir_.string());
  }
  std::string Out(const std::string& name) { return (dir_ / name).string(); }
  static std::string Read(const std::string& path) { return testing::ReadFile(path); }
};

const char* kSweep =
    "version: 1\nname: dn\nbase: base.yaml\n"
    "detectors: [{name: oracle, label: perfect}, {name: color, label: shifted}]\n"
    "eval_set: {views_per_scene: 3}\n"
    "axes: {sensor.gaussian_noise: [0, 4, 12]}\n";

// Ground truth: four 20 x 20 px boxes per image, placed by seed and view. "perfect" returns them;
// "shifted" returns them moved right by the point's noise in pixels, so its AP falls with it.
DetectorSetFn FakeSet(uint64_t throw_on_seed = 999) {
  return [throw_on_seed](const ResolvedScenario& scenario, uint64_t seed, const SweepPlan& plan) {
    if (seed == throw_on_seed) throw std::runtime_error("renderer fell over");
    const double shift = scenario.scenario.sensor.gaussian_noise;
    std::vector<EpisodeRecord> records;
    for (const SweepDetector& d : plan.detectors) {
      EpisodeRecord r;
      for (int64_t v = 0; v < plan.eval_set.views_per_scene; ++v) {
        FrameRecord f;
        f.frame = v;
        for (int k = 0; k < 4; ++k) {
          const double x = 10 + 40 * k + static_cast<double>(seed), y = 20 + 5 * v;
          GroundTruthBox g;
          g.bbox = {x, y, x + 20, y + 20};
          f.gt.push_back(g);
          Detection det;
          const double dx = d.label == "shifted" ? shift : 0;
          det.bbox = {x + dx, y, x + dx + 20, y + 20};
          det.score = 0.9 - 0.1 * k;
          f.detections.push_back(det);
        }
        r.frames.push_back(f);
        r.detector_latency_ms.push_back(0.5);
      }
      records.push_back(r);
    }
    return records;
  };
}

TEST_F(DetectorSweepTest, DetectorsAndEvalSetParseWithDocumentedDefaults) {
  WriteFileAtomic((dir_ / "w.safetensors").string(), "");
  const SweepPlan plan = Plan(
      "version: 1\nbase: base.yaml\naxes: {world.light_scale: [0.5, 1]}\n"
      "detectors:\n  - {name: ffd, weights: w.safetensors}\n  - {name: color, label: colour, "
      "score_threshold: 0.2}\n");
  ASSERT_TRUE(plan.DetectorOnly());
  ASSERT_EQ(plan.detectors.size(), 2u);
  EXPECT_EQ(plan.detectors[0].label, "ffd");  // label defaults to the name
  EXPECT_EQ(plan.detectors[0].detector.score_threshold, 0.05);
  EXPECT_EQ(plan.detectors[0].detector.weights, (dir_ / "w.safetensors").string());
  EXPECT_EQ(plan.detectors[1].label, "colour");
  EXPECT_EQ(plan.detectors[1].detector.score_threshold, 0.2);
  EXPECT_EQ(plan.eval_set.preset, "tree");  // orchard scenes: render-dataset's tree preset
  EXPECT_EQ(plan.eval_set.views_per_scene, 8);
  EXPECT_EQ(plan.runs.size(), 6u);  // 2 points x 3 seeds: a run renders once for all detectors
  EXPECT_FALSE(
      Plan("version: 1\nbase: base.yaml\naxes: {task.target_fruit: [1]}\n").DetectorOnly());
}

TEST_F(DetectorSweepTest, BadDetectorSweepsFailNamingKeyAndWhatIsExpected) {
  const std::string head = "version: 1\nbase: base.yaml\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {head + "detectors: [{name: color}]\naxes: {detector.score_threshold: [0.1, 0.5]}\n",
       "axes.detector.score_threshold: a detector-only sweep"},
      {head + "detectors: [{name: color}]\naxes: {sensor.motion_blur: [true]}\n",
       "(not motion blur)"},
      {head + "detectors: [{name: color}, {name: color}]\naxes: {world.light_scale: [1]}\n",
       "label: 'color' is listed twice"},
      {head + "detectors: [{name: yolo}]\naxes: {world.light_scale: [1]}\n", "detectors[0].name"},
      {head + "detectors: [{label: x}]\naxes: {world.light_scale: [1]}\n",
       "detectors[0].name: missing"},
      {head + "detectors: [{name: color, label: a/b}]\naxes: {world.light_scale: [1]}\n",
       "label: 'a/b': expected letters"},
      {head + "detectors: color\naxes: {world.light_scale: [1]}\n", "detectors: expected a list"},
      {head + "detectors: [{name: color, colour: red}]\naxes: {world.light_scale: [1]}\n",
       "unknown key 'detectors[0].colour'"},
      {head + "eval_set: {preset: tree}\naxes: {world.light_scale: [1]}\n",
       "eval_set: only for detector-only sweeps"},
      {head + "detectors: [{name: color}]\neval_set: {preset: bogus}\n"
              "axes: {world.light_scale: [1]}\n",
       "eval_set.preset"},
      {head + "detectors: [{name: color}]\neval_set: {views_per_scene: -1}\n"
              "axes: {world.light_scale: [1]}\n",
       "eval_set.views_per_scene"},
  };
  for (const auto& [yaml, expected] : cases) {
    try {
      Plan(yaml);
      ADD_FAILURE() << "accepted:\n" << yaml;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos)
          << e.what() << "\nexpected: " << expected;
      EXPECT_NE(std::string(e.what()).find("sweep.yaml"), std::string::npos) << e.what();
    }
  }
}

TEST_F(DetectorSweepTest, CsvHasOneRowPerPointAndDetectorAndPlotsOneLineEach) {
  const SweepPlan plan = Plan(kSweep);
  SweepRunOptions options;
  options.out_dir = Out("out");
  const SweepRunStats stats = RunDetectorSweep(plan, FakeSet(), options);
  EXPECT_EQ(stats.ran, 9);  // 3 points x 3 seeds
  const SweepMergeResult merged = MergeSweep(plan, Out("out"), false, true);
  EXPECT_EQ(merged.found, 9);
  const auto rows = ParseCsv(Read(Out("out/sweep.csv")));
  ASSERT_EQ(rows.size(), 1u + 3 * 2);
  const auto& h = rows[0];
  const size_t det = Column(h, "detector"), ap = Column(h, "AP"), ap50 = Column(h, "AP50"),
               images = Column(h, "images"), runs = Column(h, "runs"), gt = Column(h, "gt");
  for (size_t r = 1; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r][det], (r % 2 == 1) ? "perfect" : "shifted");  // point-major, file order
    EXPECT_EQ(rows[r][runs], "3");
    EXPECT_EQ(rows[r][images], "9");  // 3 seeds x 3 views
    EXPECT_EQ(rows[r][gt], "36");
  }
  for (size_t p = 0; p < 3; ++p) EXPECT_EQ(std::stod(rows[1 + 2 * p][ap]), 1.0);
  EXPECT_EQ(std::stod(rows[2][ap]), 1.0);  // shifted by 0 px
  // 4 px on 20 px boxes: IoU 0.67, above 0.5 but below the stricter thresholds.
  EXPECT_EQ(std::stod(rows[4][ap50]), 1.0);
  EXPECT_LT(std::stod(rows[4][ap]), 0.6);
  EXPECT_LT(std::stod(rows[6][ap]), std::stod(rows[4][ap]));  // 12 px: worse again
  EXPECT_EQ(std::stod(rows[6][ap50]), 0.0);                   // IoU 0.25
  for (const char* metric : {"AP", "AP_S", "AP50"}) {
    const std::string png =
        Read(Out(std::string("out/plots/") + metric + "__sensor.gaussian_noise.png"));
    ASSERT_GT(png.size(), 8u) << metric;
    EXPECT_EQ(png.substr(1, 3), "PNG");
  }
}

TEST_F(DetectorSweepTest, ShardsWorkersAndResumeGiveTheSerialCsv) {
  const SweepPlan plan = Plan(kSweep);
  SweepRunOptions serial;
  serial.out_dir = Out("serial");
  RunDetectorSweep(plan, FakeSet(), serial);
  MergeSweep(plan, Out("serial"), false, false);

  for (int64_t i = 0; i < 2; ++i) {
    SweepRunOptions shard;
    shard.out_dir = Out("sharded");
    shard.shard = {i, 2};
    shard.jobs = 3;
    if (i == 0) {  // killed after two runs, then resumed
      shard.max_episodes = 2;
      EXPECT_EQ(RunDetectorSweep(plan, FakeSet(), shard).ran, 2);
      EXPECT_THROW(MergeSweep(plan, Out("sharded"), false, false), std::runtime_error);
      shard.max_episodes = -1;
      const SweepRunStats resumed = RunDetectorSweep(plan, FakeSet(), shard);
      EXPECT_EQ(resumed.skipped, 2);
      EXPECT_EQ(resumed.ran, resumed.total - 2);
    } else {
      RunDetectorSweep(plan, FakeSet(), shard);
    }
  }
  MergeSweep(plan, Out("sharded"), false, false);
  EXPECT_EQ(Read(Out("sharded/sweep.csv")), Read(Out("serial/sweep.csv")));
}

TEST_F(DetectorSweepTest, AFailedRunCountsForEveryDetectorAndTheSweepGoesOn) {
  const SweepPlan plan = Plan(kSweep);
  SweepRunOptions options;
  options.out_dir = Out("out");
  EXPECT_EQ(RunDetectorSweep(plan, FakeSet(/*throw_on_seed=*/1), options).ran, 9);
  MergeSweep(plan, Out("out"), false, false);
  const auto rows = ParseCsv(Read(Out("out/sweep.csv")));
  const size_t exceptions = Column(rows[0], "exceptions"), images = Column(rows[0], "images");
  for (size_t r = 1; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r][exceptions], "1");
    EXPECT_EQ(rows[r][images], "6");  // the failed seed's images are missing, not invented
  }
  const std::string log = Read(Out("out/results-0-of-1.jsonl"));
  EXPECT_NE(log.find("renderer fell over"), std::string::npos);
}

TEST_F(DetectorSweepTest, RunnersAndMergeRefuseTheOtherKindOfResults) {
  const SweepPlan detector_plan = Plan(kSweep);
  const SweepPlan episode_plan =
      Plan("version: 1\nname: dn\nbase: base.yaml\naxes: {sensor.gaussian_noise: [0, 4, 12]}\n");
  SweepRunOptions options;
  options.out_dir = Out("out");
  EXPECT_THROW(RunSweep(detector_plan, {}, options), std::invalid_argument);
  EXPECT_THROW(RunDetectorSweep(episode_plan, FakeSet(), options), std::invalid_argument);
  RunDetectorSweep(detector_plan, FakeSet(), options);
  // Same ids and axis values, but episode results were asked for: an edited definition.
  EXPECT_THROW(MergeSweep(episode_plan, Out("out"), true, false), std::runtime_error);
  // A detector renamed since the run.
  std::string edited = kSweep;
  edited.replace(edited.find("shifted"), 7, "moved");
  EXPECT_THROW(MergeSweep(Plan(edited), Out("out"), false, false), std::runtime_error);
}

}  // namespace
}  // namespace ffd::eval
