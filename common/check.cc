#include "common/check.h"

#include <cstdio>
#include <cstdlib>

namespace ffd::internal {

void AbortOnBrokenInvariant(const char* condition, const std::string& message, const char* file,
                            int line) {
  std::fprintf(stderr, "%s:%d: invariant broken: %s: %s\n", file, line, condition, message.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace ffd::internal
