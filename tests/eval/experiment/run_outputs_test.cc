#include "eval/experiment/run_outputs.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "common/file_io.h"
#include "eval/experiment/episode_summary.h"
#include "eval/metrics/coco_io.h"
#include "eval/metrics/coco_summary.h"
#include "tests/eval/experiment/fake_episode.h"

namespace ffd::eval {
namespace {

namespace fs = std::filesystem;

class RunOutputsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ffdtb_run_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    scenario_ = ScenarioFromYaml(
        "version: 1\nname: r\ntask: {target_fruit: 3}\n"
        "episodes: {first: 10, count: 4}\n",
        "r.yaml");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  ResolvedScenario scenario_;
};

TEST_F(RunOutputsTest, WritesEveryFileAndCocoToolsRescoreTheSameAp) {
  RunOptions options;
  options.out_dir = dir_.string();
  const auto episodes = RunScenario(scenario_, testing::MakeFakeEpisodeFn(), options);
  ASSERT_EQ(episodes.size(), 4u);
  const auto files = WriteRunOutputs(options.out_dir, scenario_, episodes);
  ASSERT_EQ(files.size(), 5u);
  for (const auto& f : files) EXPECT_TRUE(fs::exists(f)) << f;

  // The COCO files re-score to summary.json's AP (paper sizes) through the file readers.
  const CocoGroundTruth gt = ReadCocoGroundTruth((dir_ / "ground_truth.json").string());
  const auto dt = ReadCocoDetections((dir_ / "detections.json").string(), gt);
  EvalParams params;
  const auto lines = Summarize(EvaluateCoco(gt, dt, params));
  const nlohmann::json summary = nlohmann::json::parse(ReadFile((dir_ / "summary.json").string()));
  EXPECT_DOUBLE_EQ(lines[0].value, summary["ap"]["paper"]["AP"].get<double>());
  EXPECT_GT(lines[0].value, 0.3);
  EXPECT_GE(summary["ap"]["coco"]["AP_S"].get<double>(), 0);

  // summary.json content.
  EXPECT_EQ(summary["episodes"], 4);
  EXPECT_EQ(summary["attempts"], 12);
  EXPECT_EQ(summary["target_fruit"], 12);
  EXPECT_EQ(summary["seeds"], nlohmann::json({10, 11, 12, 13}));
  EXPECT_EQ(summary["outcomes"].size(), 11u);  // every controller outcome, zeros included
  const auto ci = summary["success_rate"]["ci95"];
  EXPECT_LE(ci[0].get<double>(), summary["success_rate"]["value"].get<double>());
  EXPECT_GE(ci[1].get<double>(), summary["success_rate"]["value"].get<double>());
  EXPECT_GT(summary["time_per_pick_s"].get<double>(), 8);
  EXPECT_GT(summary["detector_latency_ms"]["p95"].get<double>(), 10);
  EXPECT_NEAR(summary["real_time_factor"]["step"].get<double>(), 2.0, 1e-9);  // fake: 0.5 s/s
  EXPECT_EQ(summary["versions"]["scenario_format"], 1);

  const std::string attempts = ReadFile((dir_ / "attempts.jsonl").string());
  EXPECT_EQ(std::count(attempts.begin(), attempts.end(), '\n'), 12);
  const nlohmann::json resolved =
      nlohmann::json::parse(ReadFile((dir_ / "resolved.json").string()));
  EXPECT_EQ(resolved["resolved"]["seeds"], summary["seeds"]);
}

TEST_F(RunOutputsTest, ResumesWithoutRepeatingAndGivesTheSameSummary) {
  int calls = 0;
  const EpisodeFn fake = testing::MakeFakeEpisodeFn();
  const EpisodeFn counting = [&](const ResolvedScenario& s, uint64_t seed) {
    ++calls;
    return fake(s, seed);
  };
  RunOptions options;
  options.out_dir = (dir_ / "a").string();
  options.max_episodes = 3;
  EXPECT_EQ(RunScenario(scenario_, counting, options).size(), 3u);
  options.max_episodes = -1;
  options.jobs = 2;
  const auto resumed = RunScenario(scenario_, counting, options);
  EXPECT_EQ(calls, 4);
  RunOptions fresh;
  fresh.out_dir = (dir_ / "b").string();
  const auto once = RunScenario(scenario_, fake, fresh);
  // Same scenario and seed give the same summary.
  EXPECT_EQ(AggregateToJson(Aggregate(resumed)), AggregateToJson(Aggregate(once)));
}

TEST_F(RunOutputsTest, ExceptionsAndBadRecordsAreCountedAsStatuses) {
  const EpisodeFn fake = testing::MakeFakeEpisodeFn();
  const EpisodeFn flaky = [&](const ResolvedScenario& s, uint64_t seed) {
    if (seed == 11) throw std::runtime_error("controller threw");
    EpisodeRecord r = fake(s, seed);
    if (seed == 12) r.status = "unstable";
    if (seed == 13) r.attempts[0].outcome = "teleported";  // not an outcome name
    return r;
  };
  RunOptions options;
  options.out_dir = dir_.string();
  const EpisodeAggregate a = Aggregate(RunScenario(scenario_, flaky, options));
  EXPECT_EQ(a.statuses.at("ok"), 1);
  EXPECT_EQ(a.statuses.at("exception"), 2);
  EXPECT_EQ(a.statuses.at("unstable"), 1);
}

TEST(EpisodeSummaryTest, AnEmptyGroupHasUndefinedMetricsNotAnError) {
  const EpisodeAggregate a = Aggregate(std::vector<EpisodeRecord>{});
  EXPECT_EQ(a.episodes, 0);
  EXPECT_EQ(a.ap_paper.ap, -1);
  EXPECT_EQ(a.time_per_pick, -1);
  EXPECT_EQ(a.success_ci.lo, 0);
  EXPECT_EQ(a.success_ci.hi, 1);
  EXPECT_FALSE(FormatSummaryTable(a).empty());
}

}  // namespace
}  // namespace ffd::eval
