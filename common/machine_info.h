// What a benchmark ran on (STYLE.md rule 10): CPU, cores, build, compiler, the libraries that
// matter to the figure, and the load. Every benchmark prints Describe(CurrentMachine(...)).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace ffd {

struct MachineInfo {
  std::string cpu;  // model name from /proc/cpuinfo
  int logical_cores = 0;
  std::string build_type;  // CMAKE_BUILD_TYPE of this binary
  std::string compiler;
  std::string hostname;
  std::vector<std::pair<std::string, std::string>> libraries;  // name, version ("MuJoCo", "2.2.2")
};

// This machine and build, with the caller's `libraries` (the base links none of them).
MachineInfo CurrentMachine(std::vector<std::pair<std::string, std::string>> libraries = {});
// One line: "CPU (N logical cores), BUILD build, COMPILER, NAME VERSION, ...".
std::string Describe(const MachineInfo& info);
// The 1, 5 and 15 minute load averages, "0.52 0.40 0.33" ("unknown" if the system gives none).
std::string LoadAverageText();

}  // namespace ffd
