#include "eval/tool/interrupt.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>

namespace ffd::eval {
namespace {

std::atomic<bool> stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the flag is set from a signal handler");

void OnSignal(int signal) {
  if (stop_requested.exchange(true)) {  // the second signal: end now, as the default would
    ::signal(signal, SIG_DFL);
    ::raise(signal);
    return;
  }
  constexpr char kMessage[] =
      "\nffdtb: stopping after the episodes in flight (again to abort now)\n";
  [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, kMessage, sizeof(kMessage) - 1);
}

}  // namespace

void InstallStopHandlers() {
  struct sigaction action = {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  for (int signal : {SIGINT, SIGTERM}) ::sigaction(signal, &action, nullptr);
}

bool StopRequested() { return stop_requested.load(); }

void RequestStop(bool stop) { stop_requested = stop; }

}  // namespace ffd::eval
