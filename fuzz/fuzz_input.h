// Helpers of the fuzz targets: the input as text, a per-process scratch file for readers that take
// a path, and the one rule of every target: bad input may throw, never crash.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace ffd::fuzz {

inline std::string Text(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Writes `bytes` to /tmp/ffdtb_fuzz_<tag>_<pid> and returns the path (rewritten for each input).
inline std::string ScratchFile(const std::string& tag, const std::string& bytes) {
  const std::string path = "/tmp/ffdtb_fuzz_" + tag + "_" + std::to_string(::getpid());
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
  }
  return path;
}

}  // namespace ffd::fuzz
