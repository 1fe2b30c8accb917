#include "common/machine_info.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <regex>

#include "common/assets.h"
#include "ffdtb/source_dir.h"

namespace ffd {
namespace {

TEST(MachineInfoTest, DescribeListsCpuBuildCompilerAndLibraries) {
  MachineInfo info;
  info.cpu = "Some CPU";
  info.logical_cores = 2;
  info.build_type = "Release";
  info.compiler = "gcc 12";
  info.libraries = {{"MuJoCo", "2.2.2"}, {"LibTorch", "1.13"}};
  EXPECT_EQ(Describe(info),
            "Some CPU (2 logical cores), Release build, gcc 12, MuJoCo 2.2.2, LibTorch 1.13");
}

TEST(MachineInfoTest, CurrentMachineKnowsThisBuild) {
  const MachineInfo info = CurrentMachine({{"X", "1"}});
  EXPECT_GT(info.logical_cores, 0);
  EXPECT_FALSE(info.build_type.empty());
  EXPECT_EQ(info.compiler.rfind("gcc ", 0), 0u);
  EXPECT_TRUE(std::regex_match(LoadAverageText(), std::regex("unknown|[0-9.]+ [0-9.]+ [0-9.]+")))
      << LoadAverageText();
}

TEST(AssetsTest, FindsTheSourceTreeOrTheOverride) {
  EXPECT_EQ(AssetsDir(), FFDTB_SOURCE_DIR "/assets");
  // A path relative to the repository root resolves from any working directory.
  EXPECT_EQ(ResolveAssetPath("assets/vehicle/aerial_manipulator.xml"),
            FFDTB_SOURCE_DIR "/assets/vehicle/aerial_manipulator.xml");
  EXPECT_EQ(ResolveAssetPath("no/such/file"), "no/such/file");
  ::setenv("FFDTB_ASSETS", "/elsewhere/assets", 1);
  EXPECT_EQ(AssetsDir(), "/elsewhere/assets");
  ::unsetenv("FFDTB_ASSETS");
}

}  // namespace
}  // namespace ffd
