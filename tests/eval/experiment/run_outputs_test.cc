#include "eval/experiment/run_outputs.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <utility>

#include "common/file_io.h"
#include "eval/experiment/episode_summary.h"
#include "eval/experiment/output_paths.h"
#include "eval/experiment/results_log.h"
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
  EXPECT_EQ(summary["outcomes"].size(), 12u);  // every controller outcome, zeros included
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

// Resume reuses a record only when its fingerprint matches: an edited scenario (same name, same
// folder) runs every episode again instead of reporting the old ones under the new scenario.
TEST_F(RunOutputsTest, AnEditedScenarioRunsAgainInsteadOfResuming) {
  int calls = 0;
  const EpisodeFn fake = testing::MakeFakeEpisodeFn();
  const EpisodeFn counting = [&](const ResolvedScenario& s, uint64_t seed) {
    ++calls;
    return fake(s, seed);
  };
  RunOptions options;
  options.out_dir = dir_.string();
  RunScenario(scenario_, counting, options);
  ASSERT_EQ(calls, 4);
  const ResolvedScenario edited = ScenarioFromYaml(
      "version: 1\nname: r\ntask: {target_fruit: 3}\ndetector: {name: color}\n"
      "episodes: {first: 10, count: 4}\n",
      "r.yaml");
  ResumeStats stats;
  const auto records = RunScenario(edited, counting, options, &stats);
  EXPECT_EQ(calls, 8) << "every episode again";
  EXPECT_EQ(records.size(), 4u);
  EXPECT_EQ(stats.skipped, 0);
  EXPECT_EQ(stats.ran, 4);
  EXPECT_EQ(stats.reasons.at("the detector, its config or weights changed"), 4);
  // A scene edit is a scenario change; the same scenario again reuses everything.
  const ResolvedScenario scene_edit = ScenarioFromYaml(
      "version: 1\nname: r\ntask: {target_fruit: 3}\ndetector: {name: color}\n"
      "scene: {overrides: [\"orchard.rows=2\"]}\nepisodes: {first: 10, count: 4}\n",
      "r.yaml");
  RunScenario(scene_edit, counting, options, &stats);
  EXPECT_EQ(stats.reasons.at("the scenario changed"), 4);
  RunScenario(scene_edit, counting, options, &stats);
  EXPECT_EQ(stats.skipped, 4);
  EXPECT_EQ(stats.ran, 0);
  EXPECT_EQ(DescribeResume(stats), "4 episodes: 4 reused, 0 run now");
  // Each line carries its fingerprint.
  const std::string log = ReadFile((dir_ / "episodes.jsonl").string());
  const nlohmann::json last = nlohmann::json::parse(log.substr(log.rfind('\n', log.size() - 2)));
  EXPECT_EQ(last["fingerprint"]["seed"], 13);
  EXPECT_EQ(last["fingerprint"]["scenario"], IdentityOf(scene_edit).scenario);
}

TEST_F(RunOutputsTest, MoreSeedsReuseTheEpisodesAlreadyRun) {
  RunOptions options;
  options.out_dir = dir_.string();
  RunScenario(scenario_, testing::MakeFakeEpisodeFn(), options);
  const ResolvedScenario more = ScenarioFromYaml(
      "version: 1\nname: r\ntask: {target_fruit: 3}\nepisodes: {first: 10, count: 6}\n", "r.yaml");
  ResumeStats stats;
  EXPECT_EQ(RunScenario(more, testing::MakeFakeEpisodeFn(), options, &stats).size(), 6u);
  EXPECT_EQ(stats.skipped, 4);
  EXPECT_EQ(stats.reasons.at("new"), 2);
}

// The weights' bytes are in the fingerprint, not their path: a retrained file runs again.
TEST_F(RunOutputsTest, NewWeightsInTheSameFileRunAgain) {
  fs::create_directories(dir_);
  const std::string weights = (dir_ / "w.safetensors").string();
  WriteFileAtomic(weights, "first weights");
  const std::string yaml = "version: 1\nname: w\ndetector: {name: ffd, weights: " + weights +
                           "}\nepisodes: {count: 2}\n";
  RunOptions options;
  options.out_dir = (dir_ / "out").string();
  ResumeStats stats;
  RunScenario(ScenarioFromYaml(yaml, "w.yaml"), testing::MakeFakeEpisodeFn(), options, &stats);
  EXPECT_EQ(stats.ran, 2);
  RunScenario(ScenarioFromYaml(yaml, "w.yaml"), testing::MakeFakeEpisodeFn(), options, &stats);
  EXPECT_EQ(stats.ran, 0);
  WriteFileAtomic(weights, "retrained weights, longer");
  RunScenario(ScenarioFromYaml(yaml, "w.yaml"), testing::MakeFakeEpisodeFn(), options, &stats);
  EXPECT_EQ(stats.reasons.at("the detector, its config or weights changed"), 2);
}

// An episode that threw runs once more on resume, with its exception reported each time; one
// that throws again stays failed and is not retried a third time.
TEST_F(RunOutputsTest, AnEpisodeThatThrewIsRetriedOnceOnResume) {
  std::map<uint64_t, int> calls;
  const EpisodeFn fake = testing::MakeFakeEpisodeFn();
  const EpisodeFn flaky = [&](const ResolvedScenario& s, uint64_t seed) {
    const int call = ++calls[seed];
    if (seed == 11 && call == 1) throw std::runtime_error("weights not found");
    if (seed == 12) throw std::runtime_error("always broken");
    return fake(s, seed);
  };
  std::vector<std::string> failed;
  RunOptions options;
  options.out_dir = dir_.string();
  options.failed = [&](const std::string& id, const EpisodeRecord& r) {
    failed.push_back(id + " " + r.message);
  };
  ResumeStats stats;
  RunScenario(scenario_, flaky, options, &stats);
  EXPECT_EQ(stats.failed, 2);
  EXPECT_EQ(failed, (std::vector<std::string>{"s11 weights not found", "s12 always broken"}));
  failed.clear();
  const auto resumed = RunScenario(scenario_, flaky, options, &stats);
  EXPECT_EQ(stats.reasons.at(kRetryReason), 2);
  EXPECT_EQ(stats.skipped, 2);
  EXPECT_EQ(stats.failed, 1);
  EXPECT_EQ(failed, std::vector<std::string>{"s12 always broken"});
  EXPECT_EQ(resumed[1].status, "ok");
  RunScenario(scenario_, flaky, options, &stats);
  EXPECT_EQ(stats.ran, 0) << "retried once only";
  EXPECT_EQ(stats.failed, 1);
  EXPECT_EQ(calls[12], 2);
}

// JSON has no infinity: an inf score would be written as null and break every later resume. The
// record is refused before it is written, and a record that does not read back runs again.
TEST_F(RunOutputsTest, AnInfiniteScoreNeverReachesTheLogAndResumeSurvivesABadLine) {
  const EpisodeFn fake = testing::MakeFakeEpisodeFn();
  const EpisodeFn inf_score = [&](const ResolvedScenario& s, uint64_t seed) {
    EpisodeRecord r = fake(s, seed);
    if (seed == 12) r.frames.at(0).detections.at(0).score = INFINITY;
    return r;
  };
  RunOptions options;
  options.out_dir = dir_.string();
  const auto records = RunScenario(scenario_, inf_score, options);
  EXPECT_EQ(records.at(2).status, "exception");
  EXPECT_NE(records.at(2).message.find("non-finite score"), std::string::npos);
  const std::string log = ReadFile((dir_ / "episodes.jsonl").string());
  EXPECT_EQ(log.find("null"), std::string::npos) << "no number became null";
  // A line written by an older build with a null score: resume runs that episode again.
  nlohmann::json line = nlohmann::json::parse(log.substr(0, log.find('\n')));
  line["frames"][0]["dt"][0]["score"] = nullptr;
  { std::ofstream(dir_ / "episodes.jsonl", std::ios::app) << line.dump() << "\n"; }
  ResumeStats stats;
  EXPECT_EQ(RunScenario(scenario_, fake, options, &stats).size(), 4u);
  EXPECT_EQ(stats.reasons.at("its record does not read back"), 1);
}

// A stop (SIGINT, SIGTERM) starts no new episode; those in flight finish and are logged, the
// records returned are what finished, and a resume completes the same summary.
TEST_F(RunOutputsTest, AStopFinishesTheEpisodesInFlightAndResumes) {
  const EpisodeFn fake = testing::MakeFakeEpisodeFn();
  std::atomic<int> started{0};
  const EpisodeFn counting = [&](const ResolvedScenario& s, uint64_t seed) {
    ++started;
    return fake(s, seed);
  };
  RunOptions options;
  options.out_dir = (dir_ / "stopped").string();
  options.jobs = 2;
  std::atomic<int> polled{0};
  options.stop = [&] { return polled++ >= 2; };  // polled once per episode: two start
  ResumeStats stats;
  const auto partial = RunScenario(scenario_, counting, options, &stats);
  EXPECT_EQ(partial.size(), 2u);
  EXPECT_EQ(stats.ran, 2);
  EXPECT_EQ(DescribeResume(stats), "4 episodes: 0 reused, 2 run now (2 new), 2 left");
  options.stop = nullptr;
  const auto resumed = RunScenario(scenario_, counting, options, &stats);
  EXPECT_EQ(stats.skipped, 2);
  EXPECT_EQ(started.load(), 4);
  RunOptions fresh;
  fresh.out_dir = (dir_ / "fresh").string();
  EXPECT_EQ(AggregateToJson(Aggregate(resumed)),
            AggregateToJson(Aggregate(RunScenario(scenario_, fake, fresh))));
}

// Two processes on one output folder would interleave records: the second is refused.
TEST_F(RunOutputsTest, OneWriterPerOutputFolderAndResultsLog) {
  fs::create_directories(dir_);
  {
    const FolderLock lock(dir_.string());
    EXPECT_THROW(FolderLock second(dir_.string()), std::runtime_error);
    const ResultsLog log((dir_ / "episodes.jsonl").string());
    EXPECT_THROW(ResultsLog((dir_ / "episodes.jsonl").string()), std::runtime_error);
  }
  EXPECT_NO_THROW(FolderLock again(dir_.string())) << "released with its holder";
}

// A run whose folder was removed and made again (by hand, or by another run now holding it)
// must not write its summaries among the new folder's files.
TEST_F(RunOutputsTest, ALockKnowsWhenItsFolderWasRemovedAndMadeAgain) {
  const FolderLock lock(dir_.string());
  EXPECT_NO_THROW(lock.CheckHeld());
  fs::remove_all(dir_);
  EXPECT_THROW(lock.CheckHeld(), std::runtime_error) << "removed";
  const FolderLock other(dir_.string());  // the folder's new owner
  EXPECT_THROW(lock.CheckHeld(), std::runtime_error) << "made again";
  EXPECT_NO_THROW(other.CheckHeld());
}

TEST(ScenarioSeedsTest, ASeedListedTwiceIsRefusedAtLoad) {
  EXPECT_THROW(ScenarioFromYaml("version: 1\nepisodes: {seeds: [1, 2, 1]}\n", "d.yaml"),
               ConfigError);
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

// Issue 17 reports the fruit passed over as unreachable beside the rate, as a share of the fruit
// selected (attempted or passed over); records from before the field read as none passed over.
// Two episodes with three attempts in all; the first passed one track over.
std::pair<EpisodeRecord, EpisodeRecord> TwoEpisodesOneTrackPassedOver() {
  EpisodeRecord a, b;
  a.seed = 1;
  a.attempts = {{"success", true, true, 0, 10}, {"lost_track", false, false, 12, 3}};
  a.skipped_unreachable = 1;
  b.seed = 2;
  b.attempts = {{"success", true, true, 0, 10}};
  return {a, b};
}

TEST(EpisodeSummaryTest, CountsFruitPassedOverAsUnreachableBesideTheAttempts) {
  const auto [a, b] = TwoEpisodesOneTrackPassedOver();
  const EpisodeAggregate agg = Aggregate(std::vector<EpisodeRecord>{a, b});
  EXPECT_EQ(agg.skipped_unreachable, 1);
  EXPECT_DOUBLE_EQ(agg.skipped_share, 0.25);
  EXPECT_NE(FormatSummaryTable(agg).find("unreachable    1 passed over = 0.250"),
            std::string::npos);
  EXPECT_EQ(AggregateToJson(agg)["skipped_unreachable"]["count"], 1);

  nlohmann::json j = EpisodeRecordToJson(a);
  EXPECT_EQ(EpisodeRecordFromJson(j, "t").skipped_unreachable, 1);
  j.erase("skipped_unreachable");
  EXPECT_EQ(EpisodeRecordFromJson(j, "t").skipped_unreachable, 0);
  j["skipped_unreachable"] = -1;
  EXPECT_THROW(EpisodeRecordFromJson(j, "t"), std::invalid_argument);
}

// A track passed over may be of no fruit at all (a false detection's) or of a static one: the
// judge counts apart those at a fruit that could have been picked. Records from before the field
// count every track passed over as one.
TEST(EpisodeSummaryTest, CountsApartTheTracksPassedOverThatWereAtAPickableFruit) {
  auto [a, b] = TwoEpisodesOneTrackPassedOver();
  b.skipped_unreachable = 2;
  b.skipped_pickable = 1;
  const EpisodeAggregate agg = Aggregate(std::vector<EpisodeRecord>{a, b});
  EXPECT_EQ(agg.skipped_unreachable, 3);
  EXPECT_EQ(agg.skipped_pickable, 1);
  EXPECT_DOUBLE_EQ(agg.skipped_share, 0.5);
  EXPECT_DOUBLE_EQ(agg.skipped_pickable_share, 1.0 / 6);
  EXPECT_NE(FormatSummaryTable(agg).find("3 passed over = 0.500 of the fruit selected; 1 at a "
                                         "pickable fruit = 0.167"),
            std::string::npos);
  EXPECT_EQ(AggregateToJson(agg)["skipped_pickable"]["count"], 1);

  nlohmann::json j = EpisodeRecordToJson(b);
  EXPECT_EQ(EpisodeRecordFromJson(j, "t").skipped_pickable, 1);
  j.erase("skipped_pickable");
  EXPECT_EQ(EpisodeRecordFromJson(j, "t").skipped_pickable, 2);
  j["skipped_pickable"] = 3;
  EXPECT_THROW(EpisodeRecordFromJson(j, "t"), std::invalid_argument);
}

}  // namespace
}  // namespace ffd::eval
