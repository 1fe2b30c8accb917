// Progress on stderr for runs, sweeps and suites: a bar on a terminal, plain lines elsewhere.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>
#include <utility>

namespace ffd::eval {

// Bars redraw in place on a terminal. Into a file or a CI log every redraw would be one more
// line, so there the bars print a plain line per finished unit instead.
inline bool StderrIsTerminal() {
  static const bool terminal = ::isatty(::fileno(stderr)) != 0;
  return terminal;
}

// "[####......]", 30 cells filled for `fraction` in [0, 1].
inline std::string BarCells(double fraction) {
  const int width = 30;
  const int filled = std::clamp(static_cast<int>(width * fraction), 0, width);
  return "[" + std::string(filled, '#') + std::string(width - filled, '.') + "]";
}

inline void PrintProgress(const std::string& what, int64_t done, int64_t total) {
  if (!StderrIsTerminal()) {
    std::fprintf(stderr, "%s %lld/%lld\n", what.c_str(), static_cast<long long>(done),
                 static_cast<long long>(total));
    return;
  }
  std::fprintf(stderr, "\r%s %s %lld/%lld", what.c_str(),
               BarCells(total > 0 ? static_cast<double>(done) / total : 1.0).c_str(),
               static_cast<long long>(done), static_cast<long long>(total));
  if (done >= total) std::fputc('\n', stderr);
  std::fflush(stderr);
}

// The bar for a run of episodes, finer than whole episodes: a running episode counts by its
// simulated time over the time limit (an upper bound on its length: episodes end early once their
// fruit are picked), and the line names the running episodes. Thread-safe; redraws at most four
// times a second, and always when an episode ends.
class EpisodeProgressBar {
 public:
  EpisodeProgressBar(std::string what, int64_t total, double time_limit)
      : what_(std::move(what)), total_(total), time_limit_(time_limit) {}

  // From the worker threads, about once per simulated second of each episode.
  void Running(uint64_t seed, double sim_time) {
    std::lock_guard<std::mutex> lock(mutex_);
    running_[seed] = sim_time;
    if (!StderrIsTerminal()) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_draw_ < std::chrono::milliseconds(250)) return;
    last_draw_ = now;
    Draw();
  }
  void Finished(uint64_t seed) {
    std::lock_guard<std::mutex> lock(mutex_);
    running_.erase(seed);
  }
  // After each episode (RunOptions::progress).
  void Done(int64_t done) {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = done;
    if (!StderrIsTerminal()) {
      std::fprintf(stderr, "%s %lld/%lld episodes\n", what_.c_str(), static_cast<long long>(done_),
                   static_cast<long long>(total_));
      return;
    }
    Draw();
    if (done_ >= total_) std::fputc('\n', stderr);
  }

 private:
  void Draw() {
    double units = static_cast<double>(done_);
    std::string detail;
    for (const auto& [seed, t] : running_) {
      units += time_limit_ > 0 ? std::min(1.0, t / time_limit_) : 0.0;
      detail += (detail.empty() ? "; running s" : ", s") + std::to_string(seed) + " at " +
                std::to_string(static_cast<int>(t)) + " s";
    }
    std::fprintf(stderr, "\r%s %s %lld/%lld episodes%s\033[K", what_.c_str(),
                 BarCells(total_ > 0 ? units / total_ : 1.0).c_str(), static_cast<long long>(done_),
                 static_cast<long long>(total_), detail.c_str());
    std::fflush(stderr);
  }

  std::string what_;
  int64_t total_;
  double time_limit_;
  std::mutex mutex_;
  int64_t done_ = 0;
  std::map<uint64_t, double> running_;  // seed -> simulated seconds so far
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace ffd::eval
