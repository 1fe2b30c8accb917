// The ffdtb tool as a user meets it: exit codes, one-line errors, nothing written on failure.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "eval/metrics/coco_io.h"
#include "eval/tool/cli.h"
#include "tests/eval/tool/run_tool.h"

namespace {

namespace fs = std::filesystem;

using ffd::eval::testing::Result;
using ffd::eval::testing::RunTool;

class CliTest : public ::testing::Test {
 protected:
  CliTest() : dir_(fs::temp_directory_path() / ("ffdtb_cli_test_" + std::to_string(::getpid()))) {
    fs::create_directories(dir_);
  }
  ~CliTest() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(CliTest, HelpListsTheSubcommands) {
  const Result r = RunTool("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("render"), std::string::npos);
  EXPECT_NE(r.output.find("bench"), std::string::npos);
}

// Number options refuse NaN and infinity before anything runs (exit 2: bad input).
TEST_F(CliTest, NumberOptionsRefuseNanAndInfinity) {
  for (const char* value : {"nan", "-inf", "INF", "1e999"}) {
    const Result r = RunTool(std::string("detect --score-threshold ") + value + " --out " +
                             (dir_ / "out").string());
    if (r.output.find("not expected: detect") != std::string::npos) GTEST_SKIP() << "no detect";
    EXPECT_EQ(r.exit_code, 2) << value << ": " << r.output;
    // NaN passes every range check (comparisons are false): it needs the finite check.
    if (std::string(value) == "nan") {
      EXPECT_NE(r.output.find("finite"), std::string::npos) << r.output;
    }
  }
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// Results of 100 000 nested arrays overflowed the stack (exit 139): the parser stops at
// kMaxJsonDepth with one line.
TEST_F(CliTest, DeeplyNestedJsonIsAnErrorNotACrash) {
  const fs::path gt = dir_ / "gt.json", deep = dir_ / "deep.json";
  std::ofstream(gt) << R"({"images": [{"id": 1, "width": 4, "height": 4}], "annotations": [],
                           "categories": [{"id": 1, "name": "fruit"}]})";
  std::ofstream(deep) << std::string(100000, '[') << std::string(100000, ']');
  const Result r = RunTool("eval-detections --gt " + gt.string() + " --dt " + deep.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("nested deeper than 64"), std::string::npos) << r.output;
  // Numbers that overflow to infinity are refused too.
  EXPECT_THROW(ffd::eval::ParseJson("[{\"score\": 1e999}]", "inf.json"), std::runtime_error);
  EXPECT_EQ(ffd::eval::ParseJson("[{\"score\": 1e300}]", "big.json")[0]["score"], 1e300);
}

TEST_F(CliTest, MissingSceneFileIsOneLineWithThePath) {
  const fs::path out = dir_ / "out";
  const Result r = RunTool("render --scene /nonexistent/orchard.xml --out " + out.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("/nonexistent/orchard.xml"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_FALSE(fs::exists(out)) << "nothing is written on failure";
}

TEST_F(CliTest, InvalidMjcfGivesMujocosMessageAndThePath) {
  const fs::path scene = dir_ / "broken.xml";
  std::ofstream(scene)
      << "<mujoco><worldbody><geom type='sphere' size='0.1' colour='red'/></worldbody></mujoco>";
  const Result r =
      RunTool("render --scene " + scene.string() + " --out " + (dir_ / "out").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find(scene.string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("colour"), std::string::npos)
      << "MuJoCo names the bad attribute: " << r.output;
}

TEST_F(CliTest, UnknownBackendListsTheValidOnes) {
  const Result r = RunTool("render --backend vulkan --out " + (dir_ / "out").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("vulkan"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("osmesa, egl"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(CliTest, UnknownCameraIsNamedAndNothingWritten) {
  const Result r = RunTool("render --camera nosuch --out " + (dir_ / "out").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("'nosuch'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(CliTest, RenderWritesThreeImagesPerCamera) {
  const Result r =
      RunTool("render --camera onboard --width 160 --height 128 --out " + (dir_ / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* name : {"onboard_rgb.png", "onboard_depth.png", "onboard_seg.png"}) {
    EXPECT_GT(fs::file_size(dir_ / "out" / name), 100u) << name;
  }
}

TEST_F(CliTest, BadOptionValueIsRejected) {
  const Result r = RunTool("render --width -5");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--width"), std::string::npos) << r.output;
}

}  // namespace

// Pipelined detection is the default for one episode at a time and off with several jobs (the
// cores are taken); --pipelined and --serial force it and exclude each other.
TEST(PipelineChoiceTest, PipelinesOneEpisodeAtATimeUnlessTold) {
  ffd::eval::PipelineChoice automatic, on, off;
  on.on = true;
  off.off = true;
  EXPECT_TRUE(automatic.For(1));
  EXPECT_FALSE(automatic.For(2));
  EXPECT_TRUE(on.For(2));
  EXPECT_FALSE(off.For(1));
  const Result r = RunTool("run --pipelined --serial");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("excludes"), std::string::npos) << r.output;
}
