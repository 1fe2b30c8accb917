// `ffdtb check`, `run`, `sweep`, `regress` as a user meets them: exit codes and one-line errors.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "ffdtb/source_dir.h"
#include "tests/eval/tool/run_tool.h"

namespace {

namespace fs = std::filesystem;

using ffd::eval::testing::Result;
using ffd::eval::testing::RunTool;

class CliScenarioTest : public ::testing::Test {
 protected:
  CliScenarioTest()
      : dir_(fs::temp_directory_path() / ("ffdtb_cli_scenario_" + std::to_string(::getpid()))) {
    fs::create_directories(dir_);
  }
  ~CliScenarioTest() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  fs::path dir_;
};

const std::string kAssets = FFDTB_SOURCE_DIR "/assets/scenarios";

TEST_F(CliScenarioTest, CheckPrintsTheResolvedScenario) {
  const Result r =
      RunTool("check " + kAssets + "/orchard_pick.yaml " + kAssets + "/farm_pick.yaml");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("orchard_pick.yaml: ok"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("resolved_seeds: [0, 1, 2, 3, 4]"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("max_pickable: 40"), std::string::npos) << r.output;  // the override
}

TEST_F(CliScenarioTest, CheckErrorIsOneLineWithFileLineAndKey) {
  const std::string bad = Write("bad.yaml", "version: 1\ntask:\n  target_fruit: 0\n");
  const Result r = RunTool("check " + bad);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.output,
            "ffdtb: error: " + bad + ":3: task.target_fruit: 0 is out of range; valid: [1, 100]\n");
}

TEST_F(CliScenarioTest, CheckSweepsAndSuites) {
  Result r = RunTool("check --kind sweep " + kAssets + "/sweeps/noise_threshold.yaml");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("12 points, 36 runs"), std::string::npos) << r.output;
  r = RunTool("check --kind suite " + kAssets + "/suites/ci.yaml");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST_F(CliScenarioTest, RunChecksTheScenarioBeforeRunningAnything) {
  const Result r = RunTool("run " + Write("bad.yaml", "version: 1\nbogus: 1\n") + " --out " +
                           (dir_ / "out").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("unknown key 'bogus'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(CliScenarioTest, EmitSlurmWritesScriptsWithoutRunning) {
  const Result r = RunTool("sweep " + kAssets + "/sweeps/noise_threshold.yaml --emit-slurm " +
                           "--slurm-shards 3 -j 2 --out " + (dir_ / "sl").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "sl" / "sweep_array.sbatch"));
  EXPECT_TRUE(fs::exists(dir_ / "sl" / "submit.sh"));
}

TEST_F(CliScenarioTest, RegressWithoutBaselineSaysHowToCreateOne) {
  const Result r =
      RunTool("regress " + kAssets + "/suites/ci.yaml --baseline " + (dir_ / "none.json").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("create it deliberately with --update"), std::string::npos) << r.output;
}

}  // namespace
