#include "eval/experiment/output_paths.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "common/file_io.h"
#include "scenes/seeds.h"

namespace ffd::eval {

namespace fs = std::filesystem;

std::string SanitizeName(const std::string& name) {
  std::string out;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-';
    out += ok ? c : '_';
  }
  const size_t first = out.find_first_not_of('.');
  out = first == std::string::npos ? "" : out.substr(first);
  if (out.size() > 100) out.resize(100);
  if (out.empty()) out = "unnamed";
  if (out == name) return out;
  // Changed: the original's digest keeps different names apart ("a/b", "a b", "a_b").
  char suffix[16];
  std::snprintf(suffix, sizeof(suffix), "-%08llx",
                static_cast<unsigned long long>(scenes::Fnv1a64(name) & 0xffffffffULL));
  return out + suffix;
}

std::string CheckName(const std::string& name, const std::string& what) {
  if (name.empty() || name.size() > kMaxNameBytes)
    throw std::invalid_argument(what + ": '" + name + "' must be 1 to " +
                                std::to_string(kMaxNameBytes) + " bytes long");
  // UTF-8: lead bytes and their continuation bytes, no overlong forms, surrogates or > U+10FFFF.
  for (size_t i = 0; i < name.size();) {
    const auto c = static_cast<unsigned char>(name[i]);
    size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    uint32_t cp = n == 1 ? c : n == 2 ? c & 0x1f : n == 3 ? c & 0x0f : c & 0x07;
    bool ok = n > 0 && i + n <= name.size();
    for (size_t k = 1; ok && k < n; ++k) {
      const auto d = static_cast<unsigned char>(name[i + k]);
      ok = (d >> 6) == 0x2;
      cp = (cp << 6) | (d & 0x3f);
    }
    const uint32_t min_cp[] = {0, 0, 0x80, 0x800, 0x10000};
    ok = ok && cp >= min_cp[n] && cp <= 0x10ffff && !(cp >= 0xd800 && cp <= 0xdfff);
    if (!ok) throw std::invalid_argument(what + ": not valid UTF-8 at byte " + std::to_string(i));
    if (cp < 0x20 || cp == 0x7f || c == '/' || c == '\\')
      throw std::invalid_argument(what + ": '" + name + "' holds a control character, '/' or '\\'");
    i += n;
  }
  return name;
}

std::string SafeJoin(const std::string& dir, const std::string& name) {
  const fs::path base = fs::path(dir).lexically_normal();
  const fs::path joined = (base / SanitizeName(name)).lexically_normal();
  const fs::path rel = joined.lexically_relative(base);
  if (rel.empty() || *rel.begin() == "..")
    throw std::runtime_error("output name '" + name + "' would leave the folder " + dir);
  return joined.string();
}

FolderLock::FolderLock(const std::string& dir)
    : dir_(dir), path_((fs::path(dir) / ".ffdtb.lock").string()) {
  EnsureDirectory(dir);
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(path_ + ": cannot open the lock file");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    throw std::runtime_error(dir +
                             ": another ffdtb process is writing this folder; wait for it to end "
                             "or use another --out");
  }
  RemoveStaleTemporaries(dir);  // the lock's holder is the folder's only writer
}

void FolderLock::CheckHeld() const {
  struct stat locked = {}, there = {};
  if (::fstat(fd_, &locked) == 0 && ::stat(path_.c_str(), &there) == 0 &&
      locked.st_dev == there.st_dev && locked.st_ino == there.st_ino)
    return;
  throw std::runtime_error(dir_ +
                           ": the folder was removed or replaced while this run wrote it; nothing "
                           "more is written there (its episodes since went with the old folder)");
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);
}

void EnsureDirectory(const std::string& dir) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw std::runtime_error(dir + ": cannot create directory: " + error.message());
}

}  // namespace ffd::eval
