#include "common/file_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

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

}  // namespace
}  // namespace ffd
