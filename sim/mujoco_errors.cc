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

}  // namespace ffd::sim
