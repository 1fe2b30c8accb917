#include "eval/machine_info.h"

#include <mujoco/mujoco.h>
#include <unistd.h>

#include <fstream>
#include <thread>

namespace ffd::eval {

MachineInfo CurrentMachine() {
  MachineInfo info;
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) == 0) {
      info.cpu = line.substr(line.find(':') + 2);
      break;
    }
  }
  info.logical_cores = static_cast<int>(std::thread::hardware_concurrency());
  info.build_type = FFDTB_BUILD_TYPE;
  info.compiler = "gcc " __VERSION__;
  const int v = mj_version();
  info.mujoco_version =
      std::to_string(v / 100) + "." + std::to_string(v / 10 % 10) + "." + std::to_string(v % 10);
  char host[256] = "";
  gethostname(host, sizeof(host) - 1);
  info.hostname = host;
  return info;
}

std::string Describe(const MachineInfo& info) {
  return info.cpu + " (" + std::to_string(info.logical_cores) + " logical cores), " +
         info.build_type + " build, " + info.compiler + ", MuJoCo " + info.mujoco_version;
}

}  // namespace ffd::eval
