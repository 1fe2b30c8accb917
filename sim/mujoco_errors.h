// MuJoCo reports fatal errors through a global callback that, by default, ends the process. The
// testbed turns them into exceptions so one bad model or GL failure ends one call, not the run.
#pragma once

#include <stdexcept>
#include <string>

namespace ffd::sim {

class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Installs (once per process) a handler that throws MujocoError and one that silences MuJoCo's
// warning printout (warnings are counted in WorldState::health instead).
void InstallMujocoHandlers();

// The linked MuJoCo's version, "2.2.2" (benchmarks print it).
std::string MujocoVersion();

}  // namespace ffd::sim
