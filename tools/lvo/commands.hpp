#pragma once
// The `lvo` subcommands. Each cmd_*.cpp registers itself with LVO_REGISTER_COMMAND, so adding a
// subcommand is adding one file (tools/lvo/CMakeLists.txt globs cmd_*.cpp). A command returns the
// process exit code: 0 ok, 2 bad usage/config, 3 bad input data (exceptions are mapped in main.cpp).
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace lvo::cli {

using CommandFn = std::function<int(const std::vector<std::string>& args)>;

struct Command {
  CommandFn run;
  std::string summary;  ///< one line for `lvo help`
};

/// Every registered subcommand by name.
std::map<std::string, Command>& command_table();

struct CommandRegistrar {
  CommandRegistrar(const char* name, CommandFn fn, const char* summary) { command_table()[name] = Command{std::move(fn), summary}; }
};

}  // namespace lvo::cli

#define LVO_REGISTER_COMMAND(NAME, FUNCTION, SUMMARY) \
  static const ::lvo::cli::CommandRegistrar lvo_command_registrar_{NAME, FUNCTION, SUMMARY}
