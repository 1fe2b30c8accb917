// Whole files: read at once, and written the one way files are written whole (ARCHITECTURE.md,
// "summaries written to a temporary file and renamed"): a reader sees the old file or the complete
// new one, never half of it, and a failed write leaves neither a partial target nor a temporary.
#pragma once

#include <fstream>
#include <string>
#include <string_view>

namespace ffd {

// A file being written: the bytes go to a temporary with a unique name in the target's folder
// (so the final rename never crosses file systems), which Commit() flushes, fsyncs and renames
// onto the target. Destroyed uncommitted, it removes the temporary and leaves the target as it
// was. Errors throw std::runtime_error naming the target and the system's reason.
class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& path() const { return path_; }
  // Flushes, fsyncs and renames the temporary onto path(); the file is complete when this returns.
  void Commit();

 private:
  std::string path_, temp_;
  int fd_ = -1;  // the temporary, kept open for fsync
  std::ofstream out_;
  bool committed_ = false;
};

// Writes `bytes` to `path` through an AtomicFile. The folder must exist.
void WriteFileAtomic(const std::string& path, std::string_view bytes);

// Reads a whole file; throws std::runtime_error naming the path.
std::string ReadFile(const std::string& path);

}  // namespace ffd
