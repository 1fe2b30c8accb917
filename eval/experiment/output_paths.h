// Output names derived from user files (scenario and sweep names, axis values) must not escape the
// output folder: names are sanitised to one path component and joins are checked.
#pragma once

#include <cstddef>
#include <string>

namespace ffd::eval {

// One safe path component: characters outside [A-Za-z0-9._-] become '_', leading dots are
// dropped (no "..", no hidden files), at most 100 characters; "" becomes "unnamed". A name that
// had to change gets "-<8 hex digits>" of its digest, so different names never share a folder.
std::string SanitizeName(const std::string& name);

// Names users give (scenario, sweep, suite, detector labels): 1 to kMaxNameBytes bytes of valid
// UTF-8 without control characters, '/' or '\\'. Returns `name`; throws std::invalid_argument
// "<what>: ..." otherwise.
inline constexpr size_t kMaxNameBytes = 100;
std::string CheckName(const std::string& name, const std::string& what);

// `dir` / SanitizeName(name); throws std::runtime_error if the result is not inside `dir`
// (it cannot be after sanitising; the check guards future edits).
std::string SafeJoin(const std::string& dir, const std::string& name);

// Creates `dir` and its parents; throws std::runtime_error naming it.
void EnsureDirectory(const std::string& dir);

// An exclusive lock (flock) on `dir`/.ffdtb.lock (creating `dir`), held while the object lives:
// two processes never write one output folder. Throws std::runtime_error naming the folder when
// another process holds it. The lock ends with the process, even a killed one; taking it removes
// the temporaries a killed holder left (common/file_io.h).
class FolderLock {
 public:
  explicit FolderLock(const std::string& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  // Throws std::runtime_error naming the folder when its lock file is no longer the one locked:
  // the folder was removed (and perhaps made again by another run) while this one wrote it, so
  // whatever this run writes now would land among another run's files.
  void CheckHeld() const;

 private:
  std::string dir_, path_;
  int fd_ = -1;
};

}  // namespace ffd::eval
