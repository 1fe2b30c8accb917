// Scenarios through the real episode runner (MakeEpisodeFn): in-loop AP end to end, from the
// labelled frames to summary.json and the COCO files that external tools re-score.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/file_io.h"
#include "eval/experiment/run_outputs.h"
#include "eval/experiment/scenario.h"
#include "eval/metrics/coco_io.h"
#include "eval/metrics/coco_summary.h"
#include "eval/tool/episode_adapter.h"
#include "tests/eval/tool/run_tool.h"

namespace ffd::eval {
namespace {

namespace fs = std::filesystem;

// One tree and the oracle: a few seconds at the spawn pose looking at the face, fruit in view.
constexpr const char* kOneTreeOracle = R"(version: 1
scene: {type: orchard, overrides: ["orchard.rows=1", "orchard.trees_per_row=1",
        "orchard.background_trees=0", "fruit.max_pickable=20"]}
detector: {name: oracle}
)";
const std::string kOracleScenario = std::string(kOneTreeOracle) + R"(name: oracle_ap
task: {target_fruit: 1, time_limit: 3}
episodes: {seeds: [1, 2]}
record: {ground_truth_every: 4}
)";

TEST(EpisodeScenarioTest, OracleScoresApOneInTheLoopAndTheCocoFilesReadBack) {
  const fs::path dir =
      fs::temp_directory_path() / ("ffdtb_oracle_ap_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const ResolvedScenario scenario = ScenarioFromYaml(kOracleScenario, "oracle_ap.yaml");
  RunOptions options;
  options.out_dir = dir.string();
  const auto episodes = RunScenario(scenario, MakeEpisodeFn(), options);
  ASSERT_EQ(episodes.size(), 2u);
  size_t boxes = 0;
  for (const EpisodeRecord& e : episodes) {
    EXPECT_EQ(e.status, "ok") << e.message;
    ASSERT_EQ(e.frames.size(), 23u) << "frames 0, 4, ..., 88 of 3 s at 30 Hz";
    for (size_t i = 0; i < e.frames.size(); ++i) EXPECT_EQ(e.frames[i].frame, 4 * int64_t(i));
    for (const FrameRecord& f : e.frames) boxes += f.gt.size();
  }
  EXPECT_GT(boxes, 20u) << "fruit in view";
  WriteRunOutputs(options.out_dir, scenario, episodes);

  const nlohmann::json summary = nlohmann::json::parse(ReadFile((dir / "summary.json").string()));
  EXPECT_EQ(summary["frames"], 46);
  for (const char* preset : {"paper", "coco"}) {
    EXPECT_DOUBLE_EQ(summary["ap"][preset]["AP"].get<double>(), 1.0) << preset;
    EXPECT_DOUBLE_EQ(summary["ap"][preset]["AP50"].get<double>(), 1.0) << preset;
  }
  // The files a COCO tool would read give the same AP through our reader.
  const CocoGroundTruth gt = ReadCocoGroundTruth((dir / "ground_truth.json").string());
  const auto dt = ReadCocoDetections((dir / "detections.json").string(), gt);
  EXPECT_EQ(gt.image_ids.size(), 46u);
  EXPECT_FALSE(dt.empty());
  EXPECT_DOUBLE_EQ(Summarize(EvaluateCoco(gt, dt, EvalParams{}))[0].value, 1.0);
  fs::remove_all(dir);
}

// The gate end to end through `ffdtb regress`: a baseline made with --update, the unchanged build
// passes against it, and a planted regression set by a scenario knob (an oracle that drops half its
// boxes: detector.config "recall=0.5") fails it on AP, with the table saying what dropped.
TEST(EpisodeScenarioTest, GatePassesAnUnchangedBuildAndFailsAPlantedRegression) {
  const fs::path dir = fs::temp_directory_path() / ("ffdtb_gate_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    fs::create_directories((dir / name).parent_path());
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const std::string scenario = R"(version: 1
name: tiny
scene: {type: orchard, overrides: ["orchard.rows=1", "orchard.trees_per_row=1",
        "orchard.background_trees=0", "fruit.max_pickable=20"]}
task: {target_fruit: 1, time_limit: 2}
episodes: {seeds: [1]}
record: {ground_truth_every: 2}
)";
  write("good/tiny.yaml", scenario + "detector: {name: oracle}\n");
  write("bad/tiny.yaml", scenario + "detector: {name: oracle, config: \"recall=0.5\"}\n");
  const std::string suite = "version: 1\nname: tiny_suite\nscenarios: [tiny.yaml]\n";
  const std::string good = write("good/suite.yaml", suite), bad = write("bad/suite.yaml", suite);
  const std::string baseline = (dir / "baseline.json").string();
  using testing::RunTool;

  testing::Result r = RunTool("regress " + good + " --baseline " + baseline + " --update");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json b = nlohmann::json::parse(ReadFile(baseline));
  EXPECT_DOUBLE_EQ(b["scenarios"]["tiny"]["AP"].get<double>(), 1.0) << b.dump();

  const std::string out = (dir / "gate").string();
  r = RunTool("regress " + good + " --baseline " + baseline + " --out " + out);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "gate/gate.json")) << r.output;
  EXPECT_NE(ReadFile((dir / "gate/report.html").string()).find("verdict ok\">passed"),
            std::string::npos);
  EXPECT_EQ(r.output.find("FAIL"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("regression gate: passed"), std::string::npos) << r.output;

  r = RunTool("regress " + bad + " --baseline " + baseline + " --out " + out);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  // The regression is caught by the AP check of episodes that ran, not by a failure to run.
  bool ap_failed = false;
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("FAIL  tiny", 0) != 0) continue;
    EXPECT_NE(line.find("dropped by more than the margin"), std::string::npos) << r.output;
    ap_failed = ap_failed || line.find(" AP ") != std::string::npos;
  }
  EXPECT_TRUE(ap_failed) << r.output;
  EXPECT_EQ(r.output.find("threw"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("no attempts"), std::string::npos) << r.output;
  EXPECT_NE(ReadFile((dir / "gate/report.html").string()).find("verdict fail\">FAILED"),
            std::string::npos)
      << "a failed gate keeps its report";
  EXPECT_NE(r.output.find("FAIL  tiny"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("regression gate failed"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

// `ffdtb run` records what a scenario asks for, one folder per episode: the video, and
// sample_frames pictures evenly spaced from the first frame on; the run's own files are unchanged.
TEST(EpisodeScenarioTest, RunWritesEachEpisodesVideoAndSampleFrames) {
  const fs::path dir = fs::temp_directory_path() / ("ffdtb_record_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "rec.yaml") << kOneTreeOracle << R"(name: rec
task: {target_fruit: 1, time_limit: 2}
episodes: {seeds: [3, 4]}
record: {video: true, sample_frames: 3, ground_truth_every: 0}
)";
  const testing::Result r =
      testing::RunTool("run " + (dir / "rec.yaml").string() + " --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("episode_<seed>/ (episode.mp4, snapshots/, sample_*.png)"),
            std::string::npos)
      << r.output;
  for (const char* seed : {"3", "4"}) {
    const fs::path episode = dir / "rec" / (std::string("episode_") + seed);
    ASSERT_TRUE(fs::exists(episode / "episode.mp4")) << episode;
    EXPECT_NE(ReadFile((dir / "rec/report.html").string())
                  .find(std::string("episode_") + seed + "/episode.mp4"),
              std::string::npos)
        << "the run's report links each video";
    EXPECT_GT(fs::file_size(episode / "episode.mp4"), 10000u) << "60 frames of video";
    std::vector<std::string> samples;
    for (const auto& entry : fs::directory_iterator(episode))
      if (entry.path().filename().string().rfind("sample_", 0) == 0)
        samples.push_back(entry.path().filename().string());
    std::sort(samples.begin(), samples.end());
    ASSERT_EQ(samples.size(), 3u) << episode;
    EXPECT_EQ(samples.front(), "sample_000000.png");
    EXPECT_GT(fs::file_size(episode / samples.front()), 1000u);
    EXPECT_FALSE(fs::exists(episode / "frames.jsonl")) << "the run's COCO files hold the frames";
  }
  EXPECT_TRUE(fs::exists(dir / "rec" / "summary.json"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ffd::eval
