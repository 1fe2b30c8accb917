// Broken internal invariants (STYLE.md's first error tier): a bug, not bad input, so the process
// aborts with where and what instead of throwing something a caller might catch and carry on.
// Bad user input throws (ConfigError, std::invalid_argument); simulation anomalies end the episode
// with a status.
#pragma once

#include <string>

namespace ffd::internal {
[[noreturn]] void AbortOnBrokenInvariant(const char* condition, const std::string& message,
                                         const char* file, int line);
}  // namespace ffd::internal

// FFD_CHECK(condition, message): aborts with "file:line: invariant broken: condition: message"
// when `condition` is false. `message` (a std::string expression) is evaluated only then.
#define FFD_CHECK(condition, message)                                                     \
  do {                                                                                    \
    if (!(condition))                                                                     \
      ::ffd::internal::AbortOnBrokenInvariant(#condition, (message), __FILE__, __LINE__); \
  } while (false)
