#include "common/file_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <stdexcept>

namespace ffd {
namespace {

std::string Folder(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? "" : path.substr(0, slash + 1);
}

std::string Name(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

[[noreturn]] void Fail(const std::string& path, const std::string& what, int error) {
  throw std::runtime_error(path + ": " + what + ": " + std::strerror(error));
}

}  // namespace

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
  static std::atomic<unsigned long> counter{0};
  // "<folder>/.<name>.tmp.<pid>.<n>": hidden, and unique across threads and processes (O_EXCL).
  for (int attempt = 0; fd_ < 0; ++attempt) {
    temp_ = Folder(path) + "." + Name(path) + ".tmp." + std::to_string(::getpid()) + "." +
            std::to_string(counter++);
    fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ < 0 && (errno != EEXIST || attempt > 100))
      Fail(path, "cannot create a temporary file beside it", errno);
  }
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    const int error = errno;
    ::close(fd_);
    std::remove(temp_.c_str());
    Fail(path, "cannot open its temporary file " + temp_, error);
  }
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  out_.close();
  ::close(fd_);
  std::remove(temp_.c_str());
}

void AtomicFile::Commit() {
  out_.close();
  const int close_error = out_ ? 0 : (errno ? errno : EIO);
  if (close_error) Fail(path_, "write failed", close_error);
  if (::fsync(fd_) != 0) Fail(path_, "fsync failed", errno);
  if (::close(fd_) != 0) {
    fd_ = -1;
    Fail(path_, "close failed", errno);
  }
  fd_ = -1;
  if (std::rename(temp_.c_str(), path_.c_str()) != 0)
    Fail(path_, "cannot rename " + temp_ + " onto it", errno);
  committed_ = true;
}

void WriteFileAtomic(const std::string& path, std::string_view bytes) {
  AtomicFile file(path);
  file.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  file.Commit();
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open for reading");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error(path + ": read failed");
  return text;
}

}  // namespace ffd
