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

// Lines of an edited sweep are stale: the merge leaves them out (never mixes them in) and says so.
TEST_F(SweepTest, ResultsOfAnEditedSweepAreLeftOutOfTheMerge) {
  const SweepPlan plan = Plan(kGrid);
  SweepRunOptions options;
  options.out_dir = Out("edited");
  RunSweep(plan, testing::MakeFakeEpisodeFn(), options);
  std::string edited = kGrid;
  edited.replace(edited.find("[0, 10]"), 7, "[0, 20]");
  EXPECT_THROW(MergeSweep(Plan(edited), options.out_dir, false, false), std::runtime_error);
  const SweepMergeResult partial = MergeSweep(Plan(edited), options.out_dir, true, false);
  EXPECT_EQ(partial.found, 6) << "the points with noise 0 are unchanged";
  EXPECT_EQ(partial.stale, 6);
  // Running the edited sweep replaces exactly the stale runs.
  const SweepRunStats stats = RunSweep(Plan(edited), testing::MakeFakeEpisodeFn(), options);
  EXPECT_EQ(stats.skipped, 6);
  EXPECT_EQ(stats.reasons.at("the scenario changed"), 6);
  EXPECT_EQ(MergeSweep(Plan(edited), options.out_dir, false, false).found, 12);
}

// An edited base scenario keeps every axis value the same: axis values alone would merge the old
// episodes silently; fingerprints run them again.
TEST_F(SweepTest, AnEditedBaseScenarioRunsTheSweepAgain) {
  SweepRunOptions options;
  options.out_dir = Out("base_edit");
  RunSweep(Plan(kGrid), testing::MakeFakeEpisodeFn(), options);
  WriteFileAtomic((dir_ / "base.yaml").string(),
                  "version: 1\nname: base\ntask: {target_fruit: 2}\nepisodes: {count: 2}\n");
  EXPECT_THROW(MergeSweep(Plan(kGrid), options.out_dir, false, false), std::runtime_error);
  const SweepRunStats stats = RunSweep(Plan(kGrid), testing::MakeFakeEpisodeFn(), options);
  EXPECT_EQ(stats.skipped, 0);
  EXPECT_EQ(stats.reasons.at("the scenario changed"), 12);
  EXPECT_EQ(MergeSweep(Plan(kGrid), options.out_dir, false, false).found, 12);
}

TEST_F(SweepTest, AThrowingRunIsRetriedOnceOnResume) {
  const SweepPlan plan = Plan(kGrid);
  int calls = 0;
  const EpisodeFn fake = testing::MakeFakeEpisodeFn();
  const EpisodeFn flaky = [&](const ResolvedScenario& s, uint64_t seed) {
    if (seed == 4 && calls++ < 6) throw std::runtime_error("first try fails");
    return fake(s, seed);
  };
  SweepRunOptions options;
  options.out_dir = Out("retry");
  EXPECT_EQ(RunSweep(plan, flaky, options).failed, 6);
  const SweepRunStats again = RunSweep(plan, flaky, options);
  EXPECT_EQ(again.reasons.at(kRetryReason), 6);
  EXPECT_EQ(again.failed, 0);
}

TEST_F(SweepTest, SizeIsBoundedAsPointsTimesSeeds) {
  // 20 x 50 points is the point limit; x 1001 seeds is just over a million runs.
  const std::string grid =
      "version: 1\nbase: base.yaml\naxes:\n"
      "  sensor.gaussian_noise: {start: 0, stop: 19, step: 1}\n"
      "  wind.direction_deg: {start: -180, stop: -131, step: 1}\n";
  EXPECT_EQ(Plan(grid).points.size(), 1000u);
  EXPECT_THROW(Plan(grid + "seeds: {first: 0, count: 1001}\n"), ConfigError);
  EXPECT_THROW(Plan("version: 1\nbase: base.yaml\nmode: random\nsamples: 1001\n"
                    "axes: {wind.mean_speed: {uniform: [0, 1]}}\n"),
               ConfigError)
      << "one point over the limit";
  EXPECT_THROW(Plan("version: 1\nbase: base.yaml\nmode: random\nsamples: 100000000\n"
                    "axes: {wind.mean_speed: {uniform: [0, 1]}}\n"),
               ConfigError);
  EXPECT_THROW(Plan("version: 1\nbase: base.yaml\naxes: {wind.mean_speed: [1]}\n"
                    "seeds: [1, 2, 1]\n"),
               ConfigError)
      << "a seed listed twice";
}

TEST_F(SweepTest, PlotsArePngsPerMetricAndAxis) {
  const SweepPlan plan = Plan(kGrid);
  SweepRunOptions options;
  options.out_dir = Out("plots");
  RunSweep(plan, testing::MakeFakeEpisodeFn(), options);
  const SweepMergeResult merged = MergeSweep(plan, options.out_dir, false, true);
  // merged_results.json, the csv and (success, AP, AP_S) x 2 axes
  EXPECT_EQ(merged.files.size(), 2u + 3 * 2);
  const std::string png = ReadFile(Out("plots") + "/plots/success__sensor.gaussian_noise.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  if (const char* keep = std::getenv("FFDTB_KEEP_PLOTS"))  // for looking at them
    fs::copy(Out("plots") + "/plots", keep,
             fs::copy_options::recursive | fs::copy_options::overwrite_existing);
}

// Names that sanitise alike keep folders of their own: the changed ones carry their digest.
TEST(OutputPathsTest, DifferentNamesNeverShareAFolder) {
  const std::set<std::string> folders = {SanitizeName("a/b"), SanitizeName("a b"),
                                         SanitizeName("a_b"), SanitizeName("a\\b")};
  EXPECT_EQ(folders.size(), 4u);
  EXPECT_EQ(SanitizeName("a_b"), "a_b");
  EXPECT_EQ(SanitizeName("a b"), SanitizeName("a b")) << "stable";
}

TEST(OutputPathsTest, NamesAreUtf8OfBoundedLengthWithoutControlCharacters) {
  EXPECT_EQ(CheckName("caf\xc3\xa9 r\xc3\xa4tt", "name"), "caf\xc3\xa9 r\xc3\xa4tt");
  for (const std::string& bad : {std::string("\xff\xfe"), std::string("a\nb"), std::string("a/b"),
                                 std::string(101, 'x'), std::string(""), std::string("\xc0\xaf"),
                                 std::string("\xed\xa0\x80"), std::string("\xe2\x82")})
    EXPECT_THROW(CheckName(bad, "name"), std::invalid_argument) << bad;
  // At load time, so `ffdtb check` refuses it before any episode runs.
  EXPECT_THROW(
      SweepFromYaml("version: 1\nname: \"a\\tb\"\nbase: b.yaml\naxes: {a: [1]}\n", "s.yaml", "."),
      ConfigError);
  EXPECT_THROW(ScenarioFromYaml("version: 1\nname: bad\xffname\n", "n.yaml"), ConfigError);
}

TEST(OutputPathsTest, NamesCannotEscapeTheOutputFolder) {
  EXPECT_EQ(SanitizeName("../x").substr(0, 3), "_x-");
  EXPECT_EQ(SanitizeName("../../etc/passwd").substr(0, 15), "_.._etc_passwd-");
  EXPECT_EQ(SanitizeName("..").substr(0, 8), "unnamed-");
  EXPECT_EQ(SanitizeName("/abs").substr(0, 5), "_abs-");
  EXPECT_EQ(SanitizeName("ok-name_1.2"), "ok-name_1.2");
  for (const std::string evil : {"../x", "..", "/etc/passwd", "a/../../b", "..\\..\\c"}) {
    const fs::path joined = SafeJoin("/tmp/out", evil);
    EXPECT_EQ(joined.parent_path(), fs::path("/tmp/out")) << evil;
  }
}

TEST_F(SweepTest, SweepNameIsCheckedAndSanitised) {
  std::string yaml = kGrid;
  yaml.replace(yaml.find("name: grid"), 10, "name: ../../evil");
  EXPECT_THROW(Plan(yaml), ConfigError) << "'/' is refused at load";
  yaml = kGrid;
  yaml.replace(yaml.find("name: grid"), 10, "name: my grid");
  EXPECT_EQ(Plan(yaml).name, SanitizeName("my grid"));
  EXPECT_EQ(Plan(yaml).name.substr(0, 8), "my_grid-");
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
  EXPECT_NE(array.find("#SBATCH --output=\"" + o.out_dir + "/slurm/shard-%a.log\""),
            std::string::npos)
      << array;
}

// #SBATCH lines are read by sbatch, not a shell: a newline there would start a shell line of the
// script. Times must be Slurm times; paths one line without quotes; % is doubled.
TEST_F(SweepTest, SlurmLinesCannotBeInjected) {
  SlurmOptions o;
  o.ffdtb = "/opt/ffdtb";
  o.sweep_file = "/data/s.yaml";
  o.out_dir = Out("inject");
  for (const std::string time : {"1:00:00\nrm -rf ~", "soon", "1:00:00:00", ""}) {
    o.time_limit = time;
    EXPECT_THROW(EmitSlurm(o, o.out_dir), std::invalid_argument) << time;
  }
  for (const std::string time : {"30", "1:30", "02:00:00", "2-12", "2-12:30", "2-12:30:00"}) {
    o.time_limit = time;
    EXPECT_NO_THROW(EmitSlurm(o, o.out_dir)) << time;
  }
  o.time_limit = "1:00:00";
  o.partition = "gpu\n#SBATCH --mem=1T";
  EXPECT_THROW(EmitSlurm(o, o.out_dir), std::invalid_argument);
  o.partition = "";
  for (const std::string& path : {Out("a\nb"), Out("a\"b")}) {
    o.out_dir = path;
    EXPECT_THROW(EmitSlurm(o, Out("inject")), std::invalid_argument) << path;
  }
  o.out_dir = Out("100%a");
  const std::string array = ReadFile(EmitSlurm(o, Out("inject"))[0]);
  EXPECT_NE(array.find("100%%a/slurm/shard-%a.log"), std::string::npos) << array;
}

}  // namespace
}  // namespace ffd::eval
