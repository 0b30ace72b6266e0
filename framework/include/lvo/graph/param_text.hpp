#pragma once
// Human-readable text about parameters and names, shared by config errors and `lvo plugins`.
#include <string>
#include <vector>

#include "lvo/host/plugin_registry.hpp"

namespace lvo::graph {

/// "number in [0, 10] m", "one of a|b", "bool (true/false)".
std::string describe_param_type(const host::ParamInfo& p);
/// The default as it would be written in YAML.
std::string format_default(const host::ParamInfo& p);

/// The candidate closest to `word` by edit distance, if close enough to be a likely typo.
std::string closest_name(const std::string& word, const std::vector<std::string>& candidates);
/// " (did you mean 'x'?)" or "", plus "; expected one of: a, b, c" when `list_all`.
std::string suggestion(const std::string& word, const std::vector<std::string>& candidates, bool list_all = true);

}  // namespace lvo::graph
