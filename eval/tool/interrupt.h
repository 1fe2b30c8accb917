// Stopping a run cleanly: the first SIGINT or SIGTERM asks the runners to start no new episode
// (those in flight finish and are logged, the summary is written for what finished); a second
// one ends the process at once (the results log stays readable: its torn last line is cut on
// resume).
#pragma once

#include <stdexcept>

namespace ffd::eval {

// Installs the handlers (idempotent). The tools call it before running episodes.
void InstallStopHandlers();
// Whether a stop was asked for (async-signal-safe flag; readable from any thread).
bool StopRequested();
// For tests: asks for a stop as the first signal would, or clears the request.
void RequestStop(bool stop = true);

// Thrown by a tool after it wrote what finished of an interrupted run; exit code
// kExitInterrupted. The message says how to resume.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ffd::eval
