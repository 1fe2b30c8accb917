// Bad user input in a configuration (a file, a --set override, a struct built in code): the
// message names file, line, key, value and what was expected. The CLI turns it into one line on
// stderr and a non-zero exit.
#pragma once

#include <stdexcept>

namespace ffd {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ffd
