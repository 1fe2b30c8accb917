// A one-line progress bar on stderr for runs, sweeps and suites.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace ffd::eval {

inline void PrintProgress(const std::string& what, int64_t done, int64_t total) {
  const int width = 30;
  const int filled = total > 0 ? static_cast<int>(width * done / total) : width;
  std::fprintf(stderr, "\r%s [%s%s] %lld/%lld", what.c_str(), std::string(filled, '#').c_str(),
               std::string(width - filled, '.').c_str(), static_cast<long long>(done),
               static_cast<long long>(total));
  if (done >= total) std::fputc('\n', stderr);
  std::fflush(stderr);
}

}  // namespace ffd::eval
