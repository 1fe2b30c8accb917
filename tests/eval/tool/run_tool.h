// Runs the ffdtb binary of this build (FFDTB_BIN) as a user would, for the CLI tests.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace ffd::eval::testing {

struct Result {
  int exit_code;
  std::string output;  // stdout and stderr together
};

inline Result RunTool(const std::string& args) {
  const std::string command = std::string(FFDTB_BIN) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return {-1, "popen failed"};
  std::string output;
  std::array<char, 4096> buffer;
  while (size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) output.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

}  // namespace ffd::eval::testing
