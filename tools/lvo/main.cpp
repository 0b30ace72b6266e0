// lvo — the lidarvo command line. `lvo help` lists the subcommands.
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "args.hpp"
#include "commands.hpp"
#include "lvo/errors.hpp"

namespace {

void print_help() {
  std::printf("lvo — LiDAR odometry from Ouster scans treated as images\n\nusage: lvo <command> [options]\n\ncommands:\n");
  for (const auto& [name, c] : lvo::cli::command_table()) std::printf("  %-10s %s\n", name.c_str(), c.summary.c_str());
  std::printf("\ncommon options:\n  --log-level LEVEL   trace|debug|info|warn|error|off (default info)\n"
              "\n`lvo <command> --help` shows a command's options. Exit codes: 0 ok, 1 internal/plugin error,\n"
              "2 bad usage or config, 3 bad input data.\n");
}

/// Removes "--log-level X" from args and applies it (logs go to stderr; stdout stays for results).
bool apply_log_level(std::vector<std::string>& args) {
  auto logger = spdlog::stderr_color_mt("lvo");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%l] %v");
  spdlog::set_level(spdlog::level::info);
  for (size_t i = 0; i < args.size(); ++i) {
    std::string value;
    if (args[i] == "--log-level" && i + 1 < args.size()) {
      value = args[i + 1];
      args.erase(args.begin() + static_cast<long>(i), args.begin() + static_cast<long>(i) + 2);
    } else if (args[i].rfind("--log-level=", 0) == 0) {
      value = args[i].substr(12);
      args.erase(args.begin() + static_cast<long>(i));
    } else {
      continue;
    }
    const auto level = spdlog::level::from_str(value);
    if (level == spdlog::level::off && value != "off") {
      std::fprintf(stderr, "lvo: --log-level: unknown level '%s' (trace|debug|info|warn|error|off)\n", value.c_str());
      return false;
    }
    spdlog::set_level(level);
    return true;
  }
  return true;
}

}  // namespace

namespace lvo::cli {
std::map<std::string, Command>& command_table() {
  static std::map<std::string, Command> table;  // function-local: safe from static-init order
  return table;
}
}  // namespace lvo::cli

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (!apply_log_level(args)) return 2;
  if (args.empty() || args[0] == "help" || args[0] == "--help" || args[0] == "-h") {
    print_help();
    return args.empty() ? 2 : 0;
  }
  const auto it = lvo::cli::command_table().find(args[0]);
  if (it == lvo::cli::command_table().end()) {
    std::fprintf(stderr, "lvo: unknown command '%s' (see `lvo help`)\n", args[0].c_str());
    return 2;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  try {
    return it->second.run(rest);
  } catch (const lvo::cli::UsageError& e) {
    std::fprintf(stderr, "lvo %s: %s (see `lvo %s --help`)\n", args[0].c_str(), e.message.c_str(), args[0].c_str());
    return 2;
  } catch (const lvo::ConfigError& e) {
    std::fprintf(stderr, "lvo %s: config error: %s\n", args[0].c_str(), e.what());
    return 2;
  } catch (const lvo::InputError& e) {
    std::fprintf(stderr, "lvo %s: input error: %s\n", args[0].c_str(), e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lvo %s: error: %s\n", args[0].c_str(), e.what());
    return 1;
  }
}
