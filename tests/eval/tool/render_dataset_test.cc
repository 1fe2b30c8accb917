// `ffdtb render-dataset` deletes nothing but its own scratch folder: --out is normalised, folders
// that hold the working directory are refused, and leftovers are replaced only with --overwrite.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/eval/tool/run_tool.h"

namespace ffd::eval {
namespace {

namespace fs = std::filesystem;
using testing::Result;
using testing::RunTool;

class RenderDatasetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ffdtb_render_dataset_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "work");
    std::ofstream(dir_ / "work" / "keep.txt") << "user data";
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// render-dataset run from `cwd`, so that "." is a folder the test owns.
Result RenderIn(const fs::path& cwd, const std::string& args) {
  const std::string command = "cd '" + cwd.string() + "' && " + std::string(FFDTB_BIN) +
                              " render-dataset --preset harvest --split val --images 1 "
                              "--format packed " +
                              args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof(buffer), pipe)) output.append(buffer, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

TEST_F(RenderDatasetTest, RefusesTheWorkingDirectoryAndItsAncestors) {
  const fs::path work = dir_ / "work";
  for (const std::string& out :
       std::vector<std::string>{".", "./", "..", "../..", work.string(), "/", "sub/.."}) {
    const Result r = RenderIn(work, "--overwrite --out " + out);
    EXPECT_EQ(r.exit_code, 2) << out << ": " << r.output;
    EXPECT_NE(r.output.find("name a new folder"), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(work / "keep.txt")) << out << " deleted the working directory";
  }
}

TEST_F(RenderDatasetTest, ALeftoverPartialFolderIsKeptWithoutOverwrite) {
  const fs::path work = dir_ / "work";
  fs::create_directories(work / "d.partial");
  std::ofstream(work / "d.partial" / "mine.txt") << "not render-dataset's";
  const Result r = RenderIn(work, "--out d");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("d.partial exists"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(work / "d.partial" / "mine.txt"));
}

TEST_F(RenderDatasetTest, ATrailingSlashNamesTheSameFolder) {
  const fs::path work = dir_ / "work";
  Result r = RenderIn(work, "--out d/");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(work / "d" / "data.safetensors")) << r.output;
  EXPECT_FALSE(fs::exists(work / "d.partial"));
  // Replacing it with --overwrite keeps only the new dataset and no scratch folder.
  r = RenderIn(work, "--out d/ --overwrite");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(work / "d" / "annotations.json"));
  EXPECT_FALSE(fs::exists(work / "d.partial"));
  EXPECT_FALSE(fs::exists(work / "d.partial.replaced"));
  EXPECT_TRUE(fs::exists(work / "keep.txt"));
}

}  // namespace
}  // namespace ffd::eval
