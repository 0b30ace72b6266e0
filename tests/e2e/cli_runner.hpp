#pragma once
// Runs build/bin/lvo with arguments and captures exit code, stdout and stderr.
#include <string>
#include <vector>

namespace lvo::test {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs `lvo args...` (arguments are shell-quoted); `env` is prepended as "NAME=value ...".
CliResult run_lvo(const std::vector<std::string>& args, const std::string& env = "");

std::string read_text(const std::string& path);
std::vector<std::string> data_lines(const std::string& path);  ///< non-empty lines not starting with '#'

}  // namespace lvo::test
