#include "common/machine_info.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <thread>

namespace ffd {

MachineInfo CurrentMachine(std::vector<std::pair<std::string, std::string>> libraries) {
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
  char host[256] = "";
  gethostname(host, sizeof(host) - 1);
  info.hostname = host;
  info.libraries = std::move(libraries);
  return info;
}

std::string Describe(const MachineInfo& info) {
  std::string line = info.cpu + " (" + std::to_string(info.logical_cores) + " logical cores), " +
                     info.build_type + " build, " + info.compiler;
  for (const auto& [name, version] : info.libraries) line += ", " + name + " " + version;
  return line;
}

std::string LoadAverageText() {
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) != 3) return "unknown";
  char text[64];
  std::snprintf(text, sizeof(text), "%.2f %.2f %.2f", load[0], load[1], load[2]);
  return text;
}

}  // namespace ffd
