#include "sim/mujoco_errors.h"

#include <mujoco/mujoco.h>

#include <mutex>
#include <string>

namespace ffd::sim {

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = [](const char* message) {
      throw MujocoError(std::string("MuJoCo error: ") + message);
    };
    mju_user_warning = [](const char*) {};
  });
}

std::string MujocoVersion() {
  const int v = mj_version();
  return std::to_string(v / 100) + "." + std::to_string(v / 10 % 10) + "." + std::to_string(v % 10);
}

}  // namespace ffd::sim
