// Reports and the sensitivity analysis, on fake episodes (tests/eval/experiment/fake_episode.h).
#include "eval/report/report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <regex>

#include "common/file_io.h"
#include "eval/experiment/output_paths.h"
#include "eval/experiment/sweep.h"
#include "eval/report/failure_chain.h"
#include "eval/report/html.h"
#include "eval/report/sensitivity.h"
#include "tests/eval/experiment/fake_episode.h"
#include "tests/eval/report/report_fixture.h"
#include "tests/eval/tool/sweep_test_util.h"

namespace ffd::eval {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::TempDirTest;

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Nothing the page loads comes from the network.
void ExpectSelfContained(const std::string& html) {
  EXPECT_EQ(std::regex_search(html, std::regex("(src|href)=\"(https?:)?//")), false);
  EXPECT_EQ(html.find("<script"), std::string::npos);
}

class ReportTest : public TempDirTest {};

TEST_F(ReportTest, SensitivityFindsThePlantedDependencyAndNotTheIgnoredAxis) {
  WriteFileAtomic((dir_ / "base.yaml").string(),
                  "version: 1\nname: base\ntask: {target_fruit: 4}\nepisodes: {count: 2}\n");
  const SweepPlan plan =
      SweepFromYaml(testing::PlantedSweepYaml(40, 10), (dir_ / "p.yaml").string(), dir_.string());
  SweepRunOptions options;
  options.out_dir = (dir_ / "out").string();
  RunSweep(plan, testing::MakeFakeEpisodeFn(), options);
  MergeSweep(plan, options.out_dir, false, false);

  const report::SensitivityInput in = report::SweepSensitivityInput(options.out_dir);
  ASSERT_EQ(in.x.size(), 400u);  // 40 points x 10 seeds, every episode's conditions recorded
  const report::SensitivityResult r = report::AnalyseSensitivity(in);
  EXPECT_EQ(r.attempts, 1600);
  ASSERT_EQ(r.ranked.size(), 2u) << "noise and light scale, each fitted once";
  const report::ConditionEffect& noise = r.ranked[0];
  EXPECT_EQ(noise.name, "sensor.gaussian_noise");
  EXPECT_LT(noise.hi, 0) << "success falls with noise, the whole interval below zero";
  EXPECT_LT(noise.swing, -0.4) << "the fake loses 0.02 per DN: 0.7 at 0 DN, 0.1 at 30 DN";
  const report::ConditionEffect& light = r.ranked[1];
  EXPECT_EQ(light.name, "world.light_scale");
  EXPECT_LT(light.lo, 0);
  EXPECT_GT(light.hi, 0) << "the fake ignores light: its interval covers zero";
  EXPECT_LT(std::abs(light.coefficient), std::abs(noise.coefficient) / 5);
  // What light scale multiplies in the scene spec moves with it and is named by the axis.
  ASSERT_GE(r.dropped.size(), 1u);
  EXPECT_NE(std::find(r.dropped.begin(), r.dropped.end(),
                      "scene_spec.lighting.sun_intensity: moves with world.light_scale"),
            r.dropped.end());
  for (const std::string& d : r.dropped)
    EXPECT_NE(d.find(": moves with world.light_scale"), std::string::npos) << d;

  // Partial dependence falls with noise; the observed bins agree with the model.
  ASSERT_GE(r.dependence.size(), 1u);
  const report::PartialDependence& pd = r.dependence[0];
  EXPECT_EQ(pd.name, "sensor.gaussian_noise");
  EXPECT_GT(pd.y.front(), pd.y.back() + 0.4);
  for (size_t i = 0; i < pd.y.size(); ++i) {
    EXPECT_LE(pd.lo[i], pd.y[i]);
    EXPECT_GE(pd.hi[i], pd.y[i]);
  }
  EXPECT_GT(pd.bin_rate.front(), pd.bin_rate.back() + 0.3);
}

TEST_F(ReportTest, SensitivityIsDeterministicAndRefusesMismatchedInput) {
  report::SensitivityInput in;
  in.names = {"a"};
  for (int i = 0; i < 30; ++i) {
    in.x.push_back({static_cast<double>(i)});
    in.successes.push_back(i < 15 ? 3 : 1);
    in.attempts.push_back(3);
  }
  const report::SensitivityResult one = report::AnalyseSensitivity(in);
  const report::SensitivityResult two = report::AnalyseSensitivity(in);
  EXPECT_EQ(one.ranked[0].lo, two.ranked[0].lo);
  EXPECT_LT(one.ranked[0].coefficient, 0);
  in.attempts.pop_back();
  EXPECT_THROW(report::AnalyseSensitivity(in), std::invalid_argument);
}

TEST_F(ReportTest, EveryKindOfFolderGetsASelfContainedPage) {
  testing::WriteFakeOutputs(dir_.string());

  const std::string run = ReadFile(dir_ / "run/report.html");
  ExpectSelfContained(run);
  EXPECT_NE(run.find("<h2>Summary</h2>"), std::string::npos);
  EXPECT_NE(run.find("grasp success"), std::string::npos);
  EXPECT_NE(run.find("] Wilson"), std::string::npos) << "rates come with their intervals";
  EXPECT_NE(run.find("<h2>Identity</h2>"), std::string::npos);
  EXPECT_NE(run.find("color"), std::string::npos) << "the detector is named";
  // One row per episode in the episodes table (seeds 10..15), each with its attempts' outcomes.
  for (int seed = 10; seed < 16; ++seed)
    EXPECT_NE(run.find("<tr><td>" + std::to_string(seed) + "</td>"), std::string::npos) << seed;
  EXPECT_NE(run.find("<h2>Failure gallery</h2>"), std::string::npos);
  EXPECT_GT(Count(run, "<div class=\"gallery\">"), 0u) << "the fake fails some attempts";
  EXPECT_NE(run.find("attempt ends: "), std::string::npos) << "the chain of events";
  EXPECT_NE(run.find("precision-recall"), std::string::npos);
  EXPECT_NE(run.find("AP by occlusion"), std::string::npos);
  EXPECT_NE(run.find("AP by distance"), std::string::npos);

  const std::string sweep = ReadFile(dir_ / "sweep/report.html");
  ExpectSelfContained(sweep);
  EXPECT_EQ(Count(sweep, "src=\"data:image/png;base64,"), 6u) << "3 metrics x 2 axes";
  EXPECT_NE(sweep.find("Which conditions predict failure"), std::string::npos);
  EXPECT_NE(sweep.find("<code>sensor.gaussian_noise</code>"), std::string::npos);
  EXPECT_NE(sweep.find("failure rises with it"), std::string::npos);
  EXPECT_NE(sweep.find("success vs sensor.gaussian_noise"), std::string::npos) << "a PD plot";

  const std::string gate = ReadFile(dir_ / "gate/report.html");
  ExpectSelfContained(gate);
  EXPECT_NE(gate.find("verdict fail\">FAILED"), std::string::npos);
  EXPECT_GT(Count(gate, "<tr class=\"fail\">"), 0u);
  EXPECT_NE(gate.find("Baseline beside this run"), std::string::npos);
  EXPECT_NE(gate.find("<td>real_val</td><td>12</td><td>0.420</td><td>0.310</td>"),
            std::string::npos)
      << "the datasets' scores, baseline beside this run";
}

// An edited sweep run again in its folder leaves the old definition's lines in results-*.jsonl:
// the report shows the runs the merge accepted (merged_results.json), never the stale ones.
TEST_F(ReportTest, AnEditedSweepsReportShowsOnlyTheMergedRuns) {
  const fs::path base = dir_ / "base.yaml";
  WriteFileAtomic(base.string(), "version: 1\nname: base\ntask: {target_fruit: 4}\n");
  const EpisodeFn fake = testing::MakeFakeEpisodeFn();
  SweepRunOptions options;
  options.out_dir = (dir_ / "sweep").string();
  const auto run_and_merge = [&](int seeds) {
    const SweepPlan plan = SweepFromYaml(testing::PlantedSweepYaml(4, seeds),
                                         (dir_ / "planted.yaml").string(), dir_.string());
    RunSweep(plan, fake, options);
    MergeSweep(plan, options.out_dir, false, false);
    report::WriteReport(options.out_dir);
    return ReadFile(dir_ / "sweep/report.html");
  };
  EXPECT_NE(run_and_merge(2).find("<td>runs with results</td><td>8 of 8</td>"), std::string::npos);
  // Edited: another base scenario (every fingerprint changes) and half the seeds.
  WriteFileAtomic(base.string(), "version: 1\nname: base\ntask: {target_fruit: 3}\n");
  const std::string edited = run_and_merge(1);
  EXPECT_NE(edited.find("<td>runs with results</td><td>4 of 4, "), std::string::npos) << edited;
  EXPECT_NE(edited.find("stale lines of an edited sweep left out"), std::string::npos);

  // A folder never merged: the report says how to merge it, and writes nothing.
  fs::remove(dir_ / "sweep" / kMergedResultsFile);
  fs::remove(dir_ / "sweep/report.html");
  try {
    report::WriteReport(options.out_dir);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--merge-only"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "sweep/report.html"));
}

// The chain behind a failed attempt reads the controller's box diagnostics (frames.jsonl): how
// often the target's track was fed, its longest gap, and which tests refused boxes.
TEST_F(ReportTest, AFailureChainSaysWhatBecameOfTheTargetsBoxes) {
  const fs::path ep = dir_ / "episode_7";
  fs::create_directories(ep);
  const auto frame = [](double t, const std::string& boxes) {
    return "{\"frame\":0,\"time\":" + std::to_string(t) +
           ",\"delivered\":" + std::to_string(t + 0.014) + ",\"phase\":\"approach\",\"boxes\":[" +
           boxes + "]}\n";
  };
  const std::string fed = "{\"status\":\"accepted\",\"track\":4}";
  const std::string other = "{\"status\":\"accepted\",\"track\":9}";
  const std::string spread = "{\"status\":\"depth_spread\",\"track\":-1}";
  WriteFileAtomic((ep / "frames.jsonl").string(),
                  frame(1.0, fed) + frame(1.1, spread + "," + other) + frame(1.2, spread) +
                      frame(1.3, spread) + frame(1.4, fed) + frame(9.0, fed));  // 9 s: after
  EpisodeRecord r;
  r.seed = 7;
  r.attempts.push_back({"lost_track", false, false, 0.9, 0.7});
  const nlohmann::json detail = {{"track_id", 4}, {"stem_released", false}, {"held", false}};
  std::string text;
  for (const report::ChainEvent& e : report::AttemptChain(r, 0, detail, ep.string()))
    text += e.text + "\n";
  EXPECT_NE(text.find("attempt 0 starts: track #4"), std::string::npos) << text;
  EXPECT_NE(text.find("the target's track #4 was fed by 2 of 5 delivered frames"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("no box fed the target for 3 delivered frames in a row"), std::string::npos)
      << text;
  EXPECT_NE(text.find("boxes refused during the attempt: depth_spread 3 (of 6 boxes)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("attempt ends: lost_track (stem released no, held no"), std::string::npos);
}

// `ffdtb why` on a run: every failed attempt with its chain, then the tally by outcome.
TEST_F(ReportTest, FailureChainsTextListsEveryFailedAttempt) {
  testing::WriteFakeOutputs(dir_.string());
  const std::vector<EpisodeRecord> episodes = report::RunEpisodes((dir_ / "run").string());
  int64_t failed = 0, attempts = 0;
  for (const EpisodeRecord& r : episodes)
    for (const AttemptSummary& a : r.attempts) failed += !a.success, ++attempts;
  ASSERT_GT(failed, 0);
  const std::string text = report::FailureChainsText((dir_ / "run").string());
  EXPECT_EQ(Count(text, "attempt ends: "), static_cast<size_t>(failed));
  EXPECT_NE(
      text.find(std::to_string(failed) + " of " + std::to_string(attempts) + " attempts failed: "),
      std::string::npos)
      << text;
  EXPECT_THROW(report::FailureChainsText((dir_ / "run").string(), 999), std::invalid_argument);
}

TEST_F(ReportTest, AFolderOfNoKnownKindIsAnErrorNamingIt) {
  try {
    report::WriteReport(dir_.string());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(dir_.string() + ": not an output folder"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "report.html"));
}

TEST(HtmlTest, EscapesAndEncodes) {
  EXPECT_EQ(report::Escape("<a href=\"x\">&'"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;");
  EXPECT_EQ(report::DataUri("Man", "text/plain"), "data:text/plain;base64,TWFu");
  EXPECT_EQ(report::DataUri("Ma", "a/b"), "data:a/b;base64,TWE=");
  EXPECT_EQ(report::DataUri("M", "a/b"), "data:a/b;base64,TQ==");
  EXPECT_EQ(report::Fixed(-1), "n/a");
  EXPECT_THROW(report::SvgPlot({}, {{"bad", {1, 2}, {1}, {}, {}, false}}), std::invalid_argument);
}

}  // namespace
}  // namespace ffd::eval
