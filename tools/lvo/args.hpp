#pragma once
// A small command-line parser: "--name value", "--name=value", "-x value", flags, positionals.
// Unknown options are usage errors (exit code 2) that name the option and suggest the closest.
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace lvo::cli {

struct OptionSpec {
  std::string long_name;   ///< without dashes, e.g. "config"
  char short_name = 0;     ///< e.g. 'c', 0 for none
  bool takes_value = true;
  std::string help;
  std::string value_name = "VALUE";
};

class Args {
 public:
  /// Parses argv after the subcommand. Throws UsageError.
  Args(const std::vector<std::string>& argv, const std::vector<OptionSpec>& specs);
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  std::optional<std::string> get(const std::string& name) const;
  std::string require(const std::string& name) const;  ///< throws UsageError naming the option
  double get_double(const std::string& name, double fallback) const;
  long long get_int(const std::string& name, long long fallback) const;
  const std::vector<std::string>& positionals() const { return positionals_; }

 private:
  std::map<std::string, std::string> values_;
  std::vector<std::string> positionals_;
};

/// Bad command line: exit code 2, message printed with the subcommand's usage.
struct UsageError {
  std::string message;
};

/// "  -c, --config FILE   the pipeline YAML" lines for help output.
std::string format_options(const std::vector<OptionSpec>& specs);

}  // namespace lvo::cli
