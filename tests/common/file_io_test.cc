#include "common/file_io.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ffd {
namespace {

namespace fs = std::filesystem;

class FileIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ffd_file_io_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // Names in the folder other than `keep`.
  int OtherEntries(const std::string& keep) const {
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir_)) n += e.path().filename() != keep;
    return n;
  }
  fs::path dir_;
};

TEST_F(FileIoTest, WriteFileAtomicWritesEveryByteAndLeavesNoTemporary) {
  const std::string path = (dir_ / "a.bin").string();
  const std::string bytes("x\0y\nz", 5);  // binary safe: a NUL and a newline
  WriteFileAtomic(path, bytes);
  EXPECT_EQ(ReadFile(path), bytes);
  WriteFileAtomic(path, "second");  // replaces
  EXPECT_EQ(ReadFile(path), "second");
  EXPECT_EQ(OtherEntries("a.bin"), 0);
}

TEST_F(FileIoTest, UncommittedFileLeavesTheTargetAsItWas) {
  const std::string path = (dir_ / "keep.txt").string();
  WriteFileAtomic(path, "old");
  {
    AtomicFile file(path);
    file.stream() << "half of the new";
  }  // destroyed without Commit: as if the writer threw half way
  EXPECT_EQ(ReadFile(path), "old");
  EXPECT_EQ(OtherEntries("keep.txt"), 0);
}

TEST_F(FileIoTest, StreamedFileAppearsOnlyOnCommit) {
  const std::string path = (dir_ / "s.txt").string();
  AtomicFile file(path);
  file.stream() << "line " << 1 << "\n";
  EXPECT_FALSE(fs::exists(path));
  file.Commit();
  EXPECT_EQ(ReadFile(path), "line 1\n");
}

TEST_F(FileIoTest, ErrorsNameTheTarget) {
  const std::string missing = (dir_ / "no_such_dir" / "x.txt").string();
  try {
    WriteFileAtomic(missing, "x");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(missing + ": ", 0), 0u) << e.what();
  }
  EXPECT_THROW(ReadFile(missing), std::runtime_error);
}

TEST_F(FileIoTest, RemovesOnlyTheTemporariesOfWritersNoLongerRunning) {
  // A pid that is not running: a child that has exited and been reaped.
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ASSERT_GT(dead, 0);
  ASSERT_EQ(::waitpid(dead, nullptr, 0), dead);
  const std::string stale = ".a.json.tmp." + std::to_string(dead) + ".0";
  const std::string mine = ".b.json.tmp." + std::to_string(::getpid()) + ".3";
  for (const std::string& name : {stale, mine, std::string("c.tmp"), std::string(".tmp.1.2")})
    std::ofstream(dir_ / name) << "x";
  EXPECT_EQ(RemoveStaleTemporaries(dir_.string()), 1);
  EXPECT_FALSE(fs::exists(dir_ / stale));
  EXPECT_TRUE(fs::exists(dir_ / mine)) << "a running writer's temporary stays";
  EXPECT_TRUE(fs::exists(dir_ / "c.tmp")) << "not an AtomicFile temporary";
  EXPECT_TRUE(fs::exists(dir_ / ".tmp.1.2"));
  EXPECT_EQ(RemoveStaleTemporaries((dir_ / "missing").string()), 0);
}

TEST_F(FileIoTest, AReplaceableFolderIsNeverTheWorkingDirectoryOrAboveIt) {
  const fs::path work = dir_ / "work";
  fs::create_directories(work / "sub");
  const fs::path before = fs::current_path();
  fs::current_path(work);
  EXPECT_EQ(ReplaceableFolder("d/", "t"), fs::weakly_canonical(work / "d").string());
  EXPECT_EQ(ReplaceableFolder("sub/../d", "t"), fs::weakly_canonical(work / "d").string());
  EXPECT_EQ(ReplaceableFolder("sub", "t"), fs::weakly_canonical(work / "sub").string());
  fs::create_directory_symlink(work, dir_ / "link");
  const std::vector<std::string> refused = {".", "./",     "..",          "../..",
                                            "/", "sub/..", work.string(), (dir_ / "link").string()};
  for (const std::string& arg : refused) {
    try {
      ReplaceableFolder(arg, "t");
      ADD_FAILURE() << arg << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("t: --out '" + arg + "'", 0), 0u) << e.what();
    }
  }
  EXPECT_THROW(ReplaceableFolder("", "t"), std::invalid_argument);
  fs::current_path(before);
}

}  // namespace
}  // namespace ffd
