#pragma once
// Error types of the host. Each maps to one CLI exit code (see tools/lvo/main.cpp):
//   ConfigError -> 2 (bad usage, bad YAML, unknown plugin, ABI mismatch)
//   InputError  -> 3 (malformed recording, missing channel, unreadable file)
//   PluginError -> 1 (a plugin failed unexpectedly)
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

/// One scan-to-scan step could not be estimated (too few matches/inliers, degenerate
/// geometry). Recoverable: the runner falls back to a constant-velocity prediction.
class StepFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A plugin call failed for a reason other than insufficient data (a bug or broken contract).
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace lvo
