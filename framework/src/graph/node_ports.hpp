#pragma once
// The ports of each node kind: what a node consumes and what it produces.
#include <string>
#include <vector>

#include "lvo/graph/pipeline_config.hpp"

namespace lvo::graph {

struct PortSpec {
  std::string name;
  PortType type;
  bool multi = false;           ///< accepts a list of sources whose data are concatenated
  std::string default_source;   ///< bound to this when the YAML omits it ("" = required)
};

struct KindSpec {
  NodeKind kind;
  const char* word;             ///< as written in YAML `kind:`
  bool has_plugin;              ///< false for built-ins
  std::vector<PortSpec> inputs;
  PortSpec output;
};

const std::vector<KindSpec>& kind_specs();
const KindSpec* find_kind(const std::string& word);
const KindSpec& spec_of(NodeKind kind);

}  // namespace lvo::graph
