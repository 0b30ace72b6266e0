#pragma once
// One function per `lvo` subcommand. Each returns the process exit code:
//   0 ok, 2 bad usage/config, 3 bad input data (exceptions are mapped in main.cpp).
#include <string>
#include <vector>

namespace lvo::cli {

int cmd_run(const std::vector<std::string>& args);
int cmd_check(const std::vector<std::string>& args);
int cmd_plugins(const std::vector<std::string>& args);

}  // namespace lvo::cli
