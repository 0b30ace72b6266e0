#pragma once
// Error types of the host. Each maps to one CLI exit code (see tools/lvo/main.cpp):
//   ConfigError -> 2 (bad usage, bad YAML, unknown plugin, ABI mismatch)
//   InputError  -> 3 (malformed recording, missing channel, unreadable file)
#include <stdexcept>
#include <string>

namespace lvo {

/// A configuration, command line or plugin problem the user fixes by editing something.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A problem with the input data (recording, metadata JSON, trajectory file).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace lvo
