#pragma once
// Error messages that point into a YAML file: "<file>:<line>: <yaml.path>: <what>".
#include <string>

#include <yaml-cpp/yaml.h>

#include "lvo/errors.hpp"

namespace lvo::graph {

struct YamlContext {
  std::string file;

  [[noreturn]] void fail(const YAML::Node& at, const std::string& yaml_path, const std::string& what) const {
    std::string where = file;
    if (at.IsDefined() && at.Mark().line >= 0) where += ":" + std::to_string(at.Mark().line + 1);
    throw ConfigError(where + ": " + (yaml_path.empty() ? std::string("(top level)") : yaml_path) + ": " + what);
  }
};

}  // namespace lvo::graph
