// The ffdtb tool as a user meets it: exit codes, one-line errors, nothing written on failure.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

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
