#include "eval/experiment/sweep.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <set>

#include "common/file_io.h"
#include "eval/experiment/output_paths.h"
#include "eval/experiment/results_log.h"
#include "eval/experiment/slurm.h"
#include "tests/eval/experiment/fake_episode.h"

namespace ffd::eval {
namespace {

namespace fs = std::filesystem;

class SweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ffdtb_sweep_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    WriteFileAtomic((dir_ / "base.yaml").string(),
                    "version: 1\nname: base\ntask: {target_fruit: 4}\nepisodes: {count: 2}\n");
  }
  void TearDown() override { fs::remove_all(dir_); }
  SweepPlan Plan(const std::string& yaml) {
    return SweepFromYaml(yaml, "sweep.yaml", dir_.string());
  }
  std::string Out(const std::string& name) { return (dir_ / name).string(); }

  fs::path dir_;
};

const char* kGrid =
    "version: 1\nname: grid\nbase: base.yaml\naxes:\n"
    "  sensor.gaussian_noise: [0, 10]\n"
    "  detector.score_threshold: {start: 0.1, stop: 0.5, step: 0.2}\n"
    "seeds: {first: 3, count: 2}\n";

TEST_F(SweepTest, GridExpandsInDocumentedOrderWithStableIds) {
  const SweepPlan plan = Plan(kGrid);
  ASSERT_EQ(plan.points.size(), 6u);  // 2 x 3, stop included
  ASSERT_EQ(plan.runs.size(), 12u);
  EXPECT_EQ(plan.points[0].values, (std::vector<std::string>{"0", "0.1"}));
  EXPECT_EQ(plan.points[1].values, (std::vector<std::string>{"0", "0.3"}));  // last axis fastest
  EXPECT_EQ(plan.points[3].values, (std::vector<std::string>{"10", "0.1"}));
  EXPECT_EQ(plan.points[5].scenario.scenario.detector.score_threshold, 0.5);
  EXPECT_EQ(plan.points[4].scenario.scenario.sensor.gaussian_noise, 10);
  EXPECT_EQ(plan.runs[0].id, "p0000-s3");
  EXPECT_EQ(plan.runs[1].id, "p0000-s4");
  EXPECT_EQ(plan.runs[11].id, "p0005-s4");
  EXPECT_EQ(plan.points[0].scenario.seeds, (std::vector<uint64_t>{3, 4}));
}

TEST_F(SweepTest, SeedsDefaultToTheBaseScenario) {
  const SweepPlan plan = Plan("version: 1\nbase: base.yaml\naxes: {task.target_fruit: [1, 2]}\n");
  EXPECT_EQ(plan.runs.size(), 4u);
  EXPECT_EQ(plan.runs[1].seed, 1u);
}

TEST_F(SweepTest, RandomSamplingIsDeterministic) {
  const std::string yaml =
      "version: 1\nbase: base.yaml\nmode: random\nsamples: 5\nsample_seed: 4\naxes:\n"
      "  world.light_scale: {uniform: [0.5, 1.5]}\n  detector.name: [color, ffd]\n";
  const SweepPlan a = Plan(yaml), b = Plan(yaml);
  ASSERT_EQ(a.points.size(), 5u);
  std::set<std::string> distinct;
  for (size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].values, b.points[i].values);
    const double x = *a.points[i].scenario.scenario.world.light_scale;
    EXPECT_GE(x, 0.5);
    EXPECT_LT(x, 1.5);
    distinct.insert(a.points[i].values[0]);
  }
  EXPECT_EQ(distinct.size(), 5u);
}

TEST_F(SweepTest, BadAxesFailBeforeAnythingRuns) {
  auto error = [&](const std::string& yaml) {
    try {
      Plan(yaml);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("version: 1\nbase: base.yaml\naxes: {sensor.gaussian_noise: [0, 99]}\n")
                .find("sensor.gaussian_noise: 99 is out of range; valid: [0, 50] DN"),
            std::string::npos);
  EXPECT_NE(error("version: 1\nbase: base.yaml\naxes: {sensor.bogus: [1]}\n")
                .find("unknown key 'sensor.bogus'"),
            std::string::npos);
  EXPECT_NE(error("version: 1\nbase: base.yaml\naxes: {wind.mean_speed: {uniform: [0, 1]}}\n")
                .find("needs mode: random"),
            std::string::npos);
  EXPECT_NE(error("version: 1\nbase: base.yaml\naxes: {x: {start: 1, stop: 0, step: 1}}\n")
                .find("stop >= start"),
            std::string::npos);
  EXPECT_NE(
      error("version: 1\nbase: base.yaml\naxis: {}\n").find("sweep.yaml:3: unknown key 'axis'"),
      std::string::npos);
}

TEST_F(SweepTest, ShardsPartitionTheRuns) {
  const SweepPlan plan = Plan(kGrid);
  std::set<std::string> seen;
  size_t total = 0;
  for (int64_t i = 0; i < 5; ++i)
    for (const SweepRun& run : ShardRuns(plan, {i, 5})) {
      EXPECT_TRUE(seen.insert(run.id).second) << run.id;
      ++total;
    }
  EXPECT_EQ(total, plan.runs.size());
  EXPECT_EQ(ParseShard("2/4").index, 2);
  EXPECT_THROW(ParseShard("4/4"), ConfigError);
  EXPECT_THROW(ParseShard("1/2x"), ConfigError);
}

TEST_F(SweepTest, KilledSweepResumesWithoutLosingOrRepeatingEpisodes) {
  const SweepPlan plan = Plan(kGrid);
  std::atomic<int> calls{0};
  const EpisodeFn fake = testing::MakeFakeEpisodeFn();
  const EpisodeFn counting = [&](const ResolvedScenario& s, uint64_t seed) {
    ++calls;
    return fake(s, seed);
  };
  // Uninterrupted reference.
  SweepRunOptions full;
  full.out_dir = Out("full");
  RunSweep(plan, counting, full);
  MergeSweep(plan, full.out_dir, false, false);
  EXPECT_EQ(calls.load(), 12);

  // Stopped after 5 episodes, with a torn half line as a kill mid-write leaves; then resumed.
  calls = 0;
  SweepRunOptions part;
  part.out_dir = Out("resumed");
  part.max_episodes = 5;
  EXPECT_EQ(RunSweep(plan, counting, part).ran, 5);
  {
    std::ofstream torn(Out("resumed") + "/" + ShardResultsName({}), std::ios::app);
    torn << "{\"id\": \"p0004-s3\", \"epis";
  }
  EXPECT_THROW(MergeSweep(plan, part.out_dir, false, false), std::runtime_error);  // incomplete
  part.max_episodes = -1;
  const SweepRunStats stats = RunSweep(plan, counting, part);
  EXPECT_EQ(stats.skipped, 5);
  EXPECT_EQ(stats.ran, 7);
  EXPECT_EQ(calls.load(), 12);  // every episode ran exactly once
  const SweepMergeResult merged = MergeSweep(plan, part.out_dir, false, false);
  EXPECT_EQ(merged.found, 12);
  EXPECT_EQ(ReadFile(Out("resumed") + "/sweep.csv"), ReadFile(Out("full") + "/sweep.csv"));
  // A third run has nothing left to do.
  EXPECT_EQ(RunSweep(plan, counting, part).ran, 0);
}

TEST_F(SweepTest, ParallelWorkersAndShardsMergeToTheSameCsv) {
  const SweepPlan plan = Plan(kGrid);
  const EpisodeFn fake = testing::MakeFakeEpisodeFn();
  SweepRunOptions serial;
  serial.out_dir = Out("serial");
  RunSweep(plan, fake, serial);
  MergeSweep(plan, serial.out_dir, false, false);
  SweepRunOptions parallel;
  parallel.out_dir = Out("parallel");
  parallel.jobs = 4;
  for (int64_t i = 0; i < 3; ++i) {
    parallel.shard = {i, 3};
    RunSweep(plan, fake, parallel);
  }
  MergeSweep(plan, parallel.out_dir, false, false);
  const std::string csv = ReadFile(Out("serial") + "/sweep.csv");
  EXPECT_EQ(ReadFile(Out("parallel") + "/sweep.csv"), csv);
  // Header plus one row per point.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);
  EXPECT_NE(csv.find("point,sensor.gaussian_noise,detector.score_threshold,episodes"),
            std::string::npos);
}

TEST_F(SweepTest, ExceptionsEndTheEpisodeNotTheSweep) {
  const SweepPlan plan = Plan(kGrid);
  const EpisodeFn fake = testing::MakeFakeEpisodeFn();
  const EpisodeFn flaky = [&](const ResolvedScenario& s, uint64_t seed) {
    if (seed == 4) throw std::runtime_error("simulated detector crash");
    return fake(s, seed);
  };
  SweepRunOptions options;
  options.out_dir = Out("flaky");
  options.jobs = 2;
  RunSweep(plan, flaky, options);
  MergeSweep(plan, options.out_dir, false, false);
  const std::string csv = ReadFile(Out("flaky") + "/sweep.csv");
  // Each point: 2 episodes, 1 ok and 1 exception.
  EXPECT_NE(csv.find(",2,1,1,0,0,"), std::string::npos) << csv;
  const auto entries = ReadResults({Out("flaky") + "/" + ShardResultsName({})});
  EXPECT_EQ(entries.at("p0000-s4")["episode"]["message"], "simulated detector crash");
}

TEST_F(SweepTest, ResultsOfAnEditedSweepAreRejected) {
  const SweepPlan plan = Plan(kGrid);
  SweepRunOptions options;
  options.out_dir = Out("edited");
  RunSweep(plan, testing::MakeFakeEpisodeFn(), options);
  std::string edited = kGrid;
  edited.replace(edited.find("[0, 10]"), 7, "[0, 20]");
  EXPECT_THROW(MergeSweep(Plan(edited), options.out_dir, true, false), std::runtime_error);
}

TEST_F(SweepTest, PlotsArePngsPerMetricAndAxis) {
  const SweepPlan plan = Plan(kGrid);
  SweepRunOptions options;
  options.out_dir = Out("plots");
  RunSweep(plan, testing::MakeFakeEpisodeFn(), options);
  const SweepMergeResult merged = MergeSweep(plan, options.out_dir, false, true);
  EXPECT_EQ(merged.files.size(), 1u + 3 * 2);  // csv + (success, AP, AP_S) x 2 axes
  const std::string png = ReadFile(Out("plots") + "/plots/success__sensor.gaussian_noise.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  if (const char* keep = std::getenv("FFDTB_KEEP_PLOTS"))  // for looking at them
    fs::copy(Out("plots") + "/plots", keep,
             fs::copy_options::recursive | fs::copy_options::overwrite_existing);
}

TEST(OutputPathsTest, NamesCannotEscapeTheOutputFolder) {
  EXPECT_EQ(SanitizeName("../x"), "_x");
  EXPECT_EQ(SanitizeName("../../etc/passwd"), "_.._etc_passwd");
  EXPECT_EQ(SanitizeName(".."), "unnamed");
  EXPECT_EQ(SanitizeName("/abs"), "_abs");
  EXPECT_EQ(SanitizeName("ok-name_1.2"), "ok-name_1.2");
  for (const std::string evil : {"../x", "..", "/etc/passwd", "a/../../b", "..\\..\\c"}) {
    const fs::path joined = SafeJoin("/tmp/out", evil);
    EXPECT_EQ(joined.parent_path(), fs::path("/tmp/out")) << evil;
  }
}

TEST_F(SweepTest, SweepNameIsSanitised) {
  std::string yaml = kGrid;
  yaml.replace(yaml.find("name: grid"), 10, "name: ../../evil");
  EXPECT_EQ(Plan(yaml).name, "_.._evil");
}

TEST_F(SweepTest, EmitsASlurmArrayAndADependentMerge) {
  SlurmOptions o;
  o.ffdtb = "/opt/ffdtb/bin/ffdtb";
  o.sweep_file = "/data/sweeps/it's.yaml";
  o.out_dir = Out("slurm");
  o.shards = 8;
  o.jobs = 4;
  const auto files = EmitSlurm(o, o.out_dir);
  ASSERT_EQ(files.size(), 3u);
  const std::string array = ReadFile(files[0]), merge = ReadFile(files[1]),
                    submit = ReadFile(files[2]);
  EXPECT_NE(array.find("#SBATCH --array=0-7"), std::string::npos);
  EXPECT_NE(array.find("#SBATCH --cpus-per-task=4"), std::string::npos);
  EXPECT_NE(array.find("--shard \"${SLURM_ARRAY_TASK_ID}/8\" -j 4 --no-merge"), std::string::npos);
  EXPECT_NE(array.find("'/data/sweeps/it'\\''s.yaml'"), std::string::npos);  // quoted for sh
  EXPECT_NE(merge.find("--merge-only"), std::string::npos);
  EXPECT_NE(submit.find("--dependency=afterok:"), std::string::npos);
  EXPECT_NE(fs::status(files[2]).permissions() & fs::perms::owner_exec, fs::perms::none);
}

}  // namespace
}  // namespace ffd::eval
