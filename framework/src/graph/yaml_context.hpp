#pragma once
// Error messages that point into a YAML file: "<file>:<line>: <yaml.path>: <what>".
#include <string>

#include <yaml-cpp/yaml.h>

#include "lvo/errors.hpp"

namespace lvo::graph {

// yaml-cpp throws InvalidNode from Type()/IsMap()/Mark() on the placeholder a missing key
// returns; only IsDefined() is safe on it. Every lookup of an optional key goes through these.
inline bool is_map(const YAML::Node& n) { return n.IsDefined() && n.IsMap(); }
inline bool is_absent(const YAML::Node& n) { return !n.IsDefined() || n.IsNull(); }
/// n[key], or an undefined node when n is not a map or lacks the key (never throws).
inline YAML::Node child(const YAML::Node& n, const std::string& key) {
  if (!is_map(n)) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& cn = n;
  return cn[key];
}

struct YamlContext {
  std::string file;

  [[noreturn]] void fail(const YAML::Node& at, const std::string& yaml_path, const std::string& what) const {
    std::string where = file;
    if (at.IsDefined() && at.Mark().line >= 0) {
      where += ':';  // not ":" + std::to_string(): GCC 12 reports a false -Wrestrict for that
      where += std::to_string(at.Mark().line + 1);
    }
    where += ": ";
    where += yaml_path.empty() ? "(top level)" : yaml_path;
    where += ": ";
    where += what;
    throw ConfigError(where);
  }
};

}  // namespace lvo::graph
