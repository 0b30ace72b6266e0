#pragma once
// Validating a YAML `params:` map against a parameter schema.
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "graph/yaml_context.hpp"
#include "lvo/graph/param_text.hpp"
#include "lvo/host/plugin_instance.hpp"
#include "lvo/host/plugin_registry.hpp"

namespace lvo::graph {

/// Every key known, every value of the declared type and within bounds/choices; defaults filled
/// in for the rest. `yaml_path` is the path of the map itself (e.g. "nodes.features.params").
/// Fails on a key given twice in `map` (YAML forbids it; yaml-cpp silently keeps the first).
void check_unique_keys(const YAML::Node& map, const std::string& path, const YamlContext& ctx);

host::ParamValues validate_params(const YAML::Node& params, const std::vector<host::ParamInfo>& schema,
                                  const std::string& yaml_path, const std::string& owner, const YamlContext& ctx);

/// Reads a validated value back (for built-in nodes).
double param_number(const host::ParamValues& values, const std::string& name);
std::string param_string(const host::ParamValues& values, const std::string& name);

}  // namespace lvo::graph
