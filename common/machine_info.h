// What a benchmark ran on (STYLE.md rule 10): CPU, cores, build, compiler, MuJoCo version.
#pragma once

#include <string>

namespace ffd::eval {

struct MachineInfo {
  std::string cpu;  // model name from /proc/cpuinfo
  int logical_cores = 0;
  std::string build_type;  // CMAKE_BUILD_TYPE of this binary
  std::string compiler;
  std::string mujoco_version;
  std::string hostname;
};

MachineInfo CurrentMachine();
// One line: "CPU (N cores), build, compiler, MuJoCo X".
std::string Describe(const MachineInfo& info);

}  // namespace ffd::eval
