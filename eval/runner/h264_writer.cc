#include "eval/runner/h264_writer.h"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace ffd::eval {
namespace {

std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", x);
  return buf;
}

// write() all of `data`; false when the reader has gone (EPIPE). SIGPIPE is blocked on this
// thread for the call and a pending one consumed, so a dead ffmpeg is an error, not a kill.
bool WriteAll(int fd, const uint8_t* data, size_t size) {
  sigset_t pipe_set, old;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old);
  bool ok = true;
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (errno == EPIPE) {
        const timespec zero{0, 0};
        sigtimedwait(&pipe_set, nullptr, &zero);
      }
      ok = false;
      break;
    }
    data += n;
    size -= static_cast<size_t>(n);
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  return ok;
}

}  // namespace

H264Writer::H264Writer(const std::string& path, int width, int height, double fps,
                       const H264Options& options)
    : path_(path), part_(path + ".part"), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width % 2 || height % 2 || !(fps > 0))
    throw std::invalid_argument("video " + path +
                                ": expected even width and height and fps > 0, "
                                "got " +
                                std::to_string(width) + "x" + std::to_string(height) + " at " +
                                Num(fps));
  const std::vector<std::string> args = {
      options.ffmpeg, "-hide_banner", "-loglevel", "error", "-nostdin", "-y",
      // Input: raw BGR frames on stdin.
      "-f", "rawvideo", "-pix_fmt", "bgr24", "-s",
      std::to_string(width) + "x" + std::to_string(height), "-r", Num(fps), "-i", "pipe:0",
      // Output: H.264 in 4:2:0 (what browsers decode), index at the front so it streams.
      "-c:v", "libx264", "-preset", options.preset, "-crf", std::to_string(options.crf), "-pix_fmt",
      "yuv420p", "-threads", "1", "-movflags", "+faststart", "-f", "mp4", part_};
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);

  // Close-on-exec, so that ffmpeg processes started by other threads do not hold this pipe open.
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0)
    throw std::runtime_error("video " + path + ": pipe: " + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  const int error = posix_spawnp(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (error != 0) {
    ::close(fds[1]);
    pid_ = -1;
    throw std::runtime_error("video " + path + ": cannot start '" + options.ffmpeg +
                             "': " + std::strerror(error) +
                             " (install Debian's ffmpeg: scripts/install_deps.sh)");
  }
  pipe_ = fds[1];
}

H264Writer::~H264Writer() { Abort(); }

void H264Writer::Write(const cv::Mat& bgr) {
  if (pipe_ < 0) throw std::logic_error("video " + path_ + ": written after Close()");
  if (bgr.type() != CV_8UC3 || bgr.cols != width_ || bgr.rows != height_)
    throw std::invalid_argument("video " + path_ + ": expected a " + std::to_string(width_) + "x" +
                                std::to_string(height_) + " BGR frame");
  const cv::Mat frame = bgr.isContinuous() ? bgr : bgr.clone();
  if (!WriteAll(pipe_, frame.data, frame.total() * frame.elemSize())) {
    Abort();
    throw std::runtime_error("video " + path_ +
                             ": ffmpeg stopped reading frames (is its libx264 encoder present?)");
  }
}

void H264Writer::Close() {
  if (pipe_ < 0) throw std::logic_error("video " + path_ + ": closed twice");
  ::close(pipe_);
  pipe_ = -1;
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  std::error_code ignored;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::filesystem::remove(part_, ignored);
    throw std::runtime_error("video " + path_ + ": ffmpeg failed (" +
                             (WIFEXITED(status)
                                  ? "exit status " + std::to_string(WEXITSTATUS(status))
                                  : std::string("killed by a signal")) +
                             ")");
  }
  std::filesystem::rename(part_, path_);
}

void H264Writer::Abort() {
  if (pipe_ >= 0) {
    ::close(pipe_);
    pipe_ = -1;
  }
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    std::error_code ignored;
    std::filesystem::remove(part_, ignored);
  }
}

}  // namespace ffd::eval
