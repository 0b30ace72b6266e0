// Loading and validating a pipeline YAML. Order of checks: syntax, top-level keys, plugin
// search path, each node (kind, plugin, params, inputs), the edges (ports, types), the output,
// acyclicity and reachability. The first problem found is reported with its file, line and path.
#include "lvo/graph/pipeline_config.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "graph/node_ports.hpp"
#include "graph/params.hpp"
#include "graph/suggest.hpp"
#include "graph/yaml_context.hpp"

namespace fs = std::filesystem;

namespace lvo {

using graph::YamlContext;

const NodeConfig& PipelineConfig::node(const std::string& name) const {
  for (const NodeConfig& n : nodes)
    if (n.name == name) return n;
  throw ConfigError(file + ": no node named '" + name + "'");
}

namespace {

void check_keys(const YAML::Node& map, const std::vector<std::string>& allowed, const std::string& path,
                const YamlContext& ctx) {
  graph::check_unique_keys(map, path, ctx);
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      ctx.fail(kv.first, path.empty() ? key : path + "." + key, "unknown key" + graph::suggestion(key, allowed));
  }
}

std::vector<std::string> read_plugin_dirs(const YAML::Node& node, const fs::path& base, const YamlContext& ctx) {
  std::vector<std::string> dirs;
  if (!node.IsDefined() || node.IsNull()) return dirs;
  if (!node.IsSequence()) ctx.fail(node, "plugin_dirs", "expected a list of folders");
  for (size_t i = 0; i < node.size(); ++i) {
    if (!node[i].IsScalar()) ctx.fail(node[i], "plugin_dirs[" + std::to_string(i) + "]", "expected a folder path");
    fs::path p = node[i].Scalar();
    dirs.push_back((p.is_absolute() ? p : base / p).lexically_normal().string());
  }
  return dirs;
}

/// Source names bound to one input port: a string or (for multi ports) a list of strings.
std::vector<std::string> read_sources(const YAML::Node& v, const graph::PortSpec& port, const std::string& path,
                                      const YamlContext& ctx) {
  std::vector<std::string> out;
  if (v.IsScalar()) {
    out.push_back(v.Scalar());
  } else if (v.IsSequence() && port.multi) {
    for (const auto& item : v) {
      if (!item.IsScalar()) ctx.fail(item, path, "expected a node name");
      out.push_back(item.Scalar());
    }
    if (out.empty()) ctx.fail(v, path, "empty list: name at least one node");
  } else {
    ctx.fail(v, path, port.multi ? "expected a node name or a list of node names" : "expected one node name");
  }
  return out;
}

NodeConfig read_node(const std::string& name, const YAML::Node& node, const std::string& path,
                     host::PluginRegistry& registry, const YamlContext& ctx) {
  if (!node.IsMap()) ctx.fail(node, path, "expected a map with kind, plugin, params, inputs");
  if (name == kSourceNodeName) ctx.fail(node, path, "'scan' is reserved for the input scan; choose another node name");
  check_keys(node, {"kind", "plugin", "params", "inputs"}, path, ctx);
  std::vector<std::string> kind_words;
  for (const auto& k : graph::kind_specs()) kind_words.push_back(k.word);
  const YAML::Node kind_node = node["kind"];
  if (!kind_node.IsDefined() || !kind_node.IsScalar()) ctx.fail(node, path + ".kind", "missing; " + graph::suggestion("", kind_words).substr(2));
  const graph::KindSpec* spec = graph::find_kind(kind_node.Scalar());
  if (!spec) ctx.fail(kind_node, path + ".kind", "unknown kind '" + kind_node.Scalar() + "'" + graph::suggestion(kind_node.Scalar(), kind_words));

  NodeConfig cfg;
  cfg.name = name;
  cfg.kind = spec->kind;
  const YAML::Node plugin_node = node["plugin"];
  if (spec->has_plugin) {
    if (!plugin_node.IsDefined() || !plugin_node.IsScalar())
      ctx.fail(node, path + ".plugin", std::string("missing: a ") + spec->word + " node names its plugin" +
                                           graph::suggestion("", registry.names(host::kind_from_name(spec->word))).substr(0));
    cfg.plugin = plugin_node.Scalar();
    const lvo_plugin_kind plugin_kind = host::kind_from_name(spec->word);
    cfg.plugin_info = registry.find(plugin_kind, cfg.plugin);
    if (!cfg.plugin_info) {
      std::string msg = std::string("unknown ") + spec->word + " plugin '" + cfg.plugin + "'" +
                        graph::suggestion(cfg.plugin, registry.names(plugin_kind));
      for (lvo_plugin_kind other : {LVO_KIND_PROJECTOR, LVO_KIND_FEATURE_FRONTEND, LVO_KIND_OUTLIER_REJECTOR, LVO_KIND_POSE_SOLVER})
        if (other != plugin_kind && registry.find(other, cfg.plugin))
          msg += std::string("; '") + cfg.plugin + "' is a " + host::kind_name(other) + " plugin, not a " + spec->word;
      for (const std::string& problem : registry.problems()) msg += "\n  (refused: " + problem + ")";
      ctx.fail(plugin_node, path + ".plugin", msg);
    }
    cfg.params = graph::validate_params(node["params"], cfg.plugin_info->params, path + ".params",
                                        std::string(spec->word) + " plugin '" + cfg.plugin + "'", ctx);
  } else {
    if (plugin_node.IsDefined()) ctx.fail(plugin_node, path + ".plugin", std::string("a ") + spec->word + " node is built in and takes no plugin");
    cfg.params = graph::validate_params(node["params"], lift_node_params(), path + ".params", "the built-in lift node", ctx);
  }

  const YAML::Node inputs = node["inputs"];
  if (!graph::is_absent(inputs) && !inputs.IsMap()) ctx.fail(inputs, path + ".inputs", "expected a map of port: node");
  std::vector<std::string> port_names;
  for (const auto& p : spec->inputs) port_names.push_back(p.name);
  if (graph::is_map(inputs)) check_keys(inputs, port_names, path + ".inputs", ctx);
  for (const graph::PortSpec& port : spec->inputs) {
    const YAML::Node v = graph::child(inputs, port.name);
    if (graph::is_absent(v)) {
      if (port.default_source.empty())
        ctx.fail(node, path + ".inputs." + port.name, std::string("missing: a ") + spec->word + " node needs its '" + port.name +
                                                          "' input (" + port_type_name(port.type) + ") bound to another node");
      cfg.inputs[port.name] = {port.default_source};
    } else {
      cfg.inputs[port.name] = read_sources(v, port, path + ".inputs." + port.name, ctx);
    }
  }
  return cfg;
}

/// Kahn's algorithm; on a cycle, names the nodes that are part of it.
std::vector<size_t> topological_order(const std::vector<NodeConfig>& nodes, const YAML::Node& nodes_yaml,
                                      const YamlContext& ctx) {
  const size_t n = nodes.size();
  auto index_of = [&](const std::string& name) {
    for (size_t i = 0; i < n; ++i)
      if (nodes[i].name == name) return i;
    return n;
  };
  std::vector<std::vector<size_t>> users(n);
  std::vector<size_t> pending(n, 0);
  for (size_t i = 0; i < n; ++i)
    for (const auto& [port, sources] : nodes[i].inputs)
      for (const std::string& s : sources)
        if (size_t j = index_of(s); j < n) {
          users[j].push_back(i);
          ++pending[i];
        }
  std::vector<size_t> order, ready;
  for (size_t i = 0; i < n; ++i)
    if (pending[i] == 0) ready.push_back(i);
  while (!ready.empty()) {
    const size_t i = ready.front();
    ready.erase(ready.begin());
    order.push_back(i);
    for (size_t u : users[i])
      if (--pending[u] == 0) ready.push_back(u);
  }
  if (order.size() != n) {
    std::string cycle;
    for (size_t i = 0; i < n; ++i)
      if (pending[i] > 0) cycle += (cycle.empty() ? "" : ", ") + nodes[i].name;
    ctx.fail(nodes_yaml, "nodes", "the graph has a cycle through: " + cycle + " (a node may only consume nodes before it)");
  }
  return order;
}

/// Every input names an existing node (optionally as "node.port" with its real output port).
/// Rewrites "node.port" to "node".
void resolve_sources(std::vector<NodeConfig>& nodes, const YAML::Node& nodes_yaml, const YamlContext& ctx) {
  std::vector<std::string> names{kSourceNodeName};
  for (const NodeConfig& n : nodes) names.push_back(n.name);
  auto output_port_of = [&](const std::string& name) -> std::string {
    for (const NodeConfig& m : nodes)
      if (m.name == name) return graph::spec_of(m.kind).output.name;
    return name == kSourceNodeName ? kSourceNodeName : "";
  };
  for (NodeConfig& n : nodes) {
    for (auto& [port, sources] : n.inputs) {
      const std::string path = "nodes." + n.name + ".inputs." + port;
      const YAML::Node at = graph::child(graph::child(graph::child(nodes_yaml, n.name), "inputs"), port);
      for (std::string& source : sources) {
        std::string node_name = source, port_name;
        if (const size_t dot = source.find('.'); dot != std::string::npos) {
          node_name = source.substr(0, dot);
          port_name = source.substr(dot + 1);
        }
        const std::string real_port = output_port_of(node_name);
        if (real_port.empty()) ctx.fail(at, path, "no node named '" + node_name + "'" + graph::suggestion(node_name, names));
        if (!port_name.empty() && port_name != real_port)
          ctx.fail(at, path, "node '" + node_name + "' has no output port '" + port_name + "' (its output is '" + real_port + "')");
        if (node_name == n.name) ctx.fail(at, path, "a node cannot consume its own output");
        source = node_name;
      }
    }
  }
}

/// The type each source produces matches the port that consumes it.
void check_types(const std::vector<NodeConfig>& nodes, const YAML::Node& nodes_yaml, const YamlContext& ctx) {
  for (const NodeConfig& n : nodes) {
    for (const graph::PortSpec& port : graph::spec_of(n.kind).inputs) {
      for (const std::string& source : n.inputs.at(port.name)) {
        PortType produced = PortType::Scan;
        for (const NodeConfig& m : nodes)
          if (m.name == source) produced = graph::spec_of(m.kind).output.type;
        if (produced != port.type)
          ctx.fail(graph::child(graph::child(graph::child(nodes_yaml, n.name), "inputs"), port.name), "nodes." + n.name + ".inputs." + port.name,
                   "'" + source + "' produces " + port_type_name(produced) + ", but this port expects " + port_type_name(port.type));
      }
    }
  }
}

std::string choose_output(const std::vector<NodeConfig>& nodes, const YAML::Node& root, const YamlContext& ctx) {
  std::vector<std::string> solvers;
  for (const NodeConfig& n : nodes)
    if (n.kind == NodeKind::Solver) solvers.push_back(n.name);
  const YAML::Node out = root["output"];
  if (out.IsDefined()) {
    if (!out.IsScalar()) ctx.fail(out, "output", "expected the name of a solver node");
    if (std::find(solvers.begin(), solvers.end(), out.Scalar()) == solvers.end())
      ctx.fail(out, "output", "'" + out.Scalar() + "' is not a solver node" + graph::suggestion(out.Scalar(), solvers));
    return out.Scalar();
  }
  if (solvers.size() == 1) return solvers.front();
  ctx.fail(root, "output", solvers.empty() ? "the graph has no solver node: add one (kind: solver) to produce the pose"
                                           : "several solver nodes: name the one that gives the trajectory with output: <node>");
}

/// Every node must contribute to the output: a dangling node is almost always a wiring mistake.
void check_reachability(const std::vector<NodeConfig>& nodes, const std::string& output, const YAML::Node& nodes_yaml,
                        const YamlContext& ctx) {
  std::set<std::string> used{output};
  for (auto it = nodes.rbegin(); it != nodes.rend(); ++it)
    if (used.count(it->name))
      for (const auto& [port, sources] : it->inputs)
        used.insert(sources.begin(), sources.end());
  for (const NodeConfig& n : nodes)
    if (!used.count(n.name))
      ctx.fail(graph::child(nodes_yaml, n.name), "nodes." + n.name, "not connected to the output '" + output + "' (nothing consumes it)");
}

/// runner.keyframe_anchoring registers scans against the anchor with a second instance of the
/// output solver, seeded by the chained pose and without features: it must be a dense solver
/// that can start from the runner's hint and run rigid (p2plane's seed / continuous_time /
/// feature_weight parameters).
void check_anchor_solver(const NodeConfig& output, const YAML::Node& runner_yaml, const YamlContext& ctx) {
  bool seed_hint = false, continuous_time = false, feature_weight = false;
  for (const host::ParamInfo& p : output.plugin_info->params) {
    if (p.name == "seed") seed_hint = std::find(p.choices.begin(), p.choices.end(), "hint") != p.choices.end();
    continuous_time = continuous_time || p.name == "continuous_time";
    feature_weight = feature_weight || p.name == "feature_weight";
  }
  if (!(seed_hint && continuous_time && feature_weight))
    ctx.fail(graph::child(runner_yaml, "keyframe_anchoring"), "runner.keyframe_anchoring",
             "needs a dense pose solver that can start from the runner's hint (parameters seed: hint, continuous_time, "
             "feature_weight, e.g. p2plane); the output node '" + output.name + "' is '" + output.plugin + "'");
}

RunnerConfig read_runner(const YAML::Node& node, const YamlContext& ctx) {
  const host::ParamValues v = graph::validate_params(node, runner_params(), "runner", "the runner", ctx);
  RunnerConfig r;
  r.min_inliers = static_cast<int>(graph::param_number(v, "min_inliers"));
  r.max_step_translation_m = graph::param_number(v, "max_step_translation_m");
  r.max_step_rotation_deg = graph::param_number(v, "max_step_rotation_deg");
  r.deskew = graph::param_number(v, "deskew") != 0.0;
  r.deskew_two_pass = graph::param_number(v, "deskew_two_pass") != 0.0;
  r.fixed_lag_smoothing = graph::param_number(v, "fixed_lag_smoothing") != 0.0;
  r.smoothing_solve_again = graph::param_number(v, "smoothing_solve_again") != 0.0;
  r.keyframes = graph::param_number(v, "keyframes") != 0.0;
  r.keyframe_max_translation_m = graph::param_number(v, "keyframe_max_translation_m");
  r.keyframe_max_rotation_deg = graph::param_number(v, "keyframe_max_rotation_deg");
  r.keyframe_min_inliers = static_cast<int>(graph::param_number(v, "keyframe_min_inliers"));
  r.keyframe_anchoring = graph::param_number(v, "keyframe_anchoring") != 0.0;
  r.anchor_every_scans = static_cast<int>(graph::param_number(v, "anchor_every_scans"));
  r.anchor_rotation_gain = graph::param_number(v, "anchor_rotation_gain");
  r.anchor_translation_gain = graph::param_number(v, "anchor_translation_gain");
  r.pose_time_fraction = graph::param_number(v, "pose_time_fraction");
  if (r.keyframe_anchoring && r.keyframes)
    ctx.fail(graph::child(node, "keyframe_anchoring"), "runner.keyframe_anchoring",
             "cannot be combined with runner.keyframes (anchoring keeps the scan-to-scan steps and pulls them towards "
             "registrations against a keyframe; turn one of them off)");
  return r;
}

}  // namespace

PipelineConfig parse_pipeline_config(const std::string& yaml_text, const std::string& path, host::PluginRegistry& registry) {
  const YamlContext ctx{path};
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                      ": YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) ctx.fail(root, "", "expected a map with 'nodes' (and optionally plugin_dirs, output, runner)");
  check_keys(root, {"plugin_dirs", "nodes", "output", "runner"}, "", ctx);

  PipelineConfig cfg;
  cfg.file = path;
  cfg.plugin_dirs = read_plugin_dirs(root["plugin_dirs"], fs::absolute(path).parent_path(), ctx);
  registry.load_directories(host::PluginRegistry::search_dirs(cfg.plugin_dirs));

  const YAML::Node nodes_yaml = root["nodes"];
  if (!nodes_yaml.IsDefined() || !nodes_yaml.IsMap() || nodes_yaml.size() == 0)
    ctx.fail(root, "nodes", "missing or empty: a pipeline needs at least projector, frontend, lift, rejector and solver nodes");
  graph::check_unique_keys(nodes_yaml, "nodes", ctx);
  std::vector<NodeConfig> nodes;
  for (const auto& kv : nodes_yaml) {
    const std::string name = kv.first.as<std::string>();
    nodes.push_back(read_node(name, kv.second, "nodes." + name, registry, ctx));
  }
  resolve_sources(nodes, nodes_yaml, ctx);
  for (size_t i : topological_order(nodes, nodes_yaml, ctx)) cfg.nodes.push_back(nodes[i]);
  check_types(cfg.nodes, nodes_yaml, ctx);
  cfg.output_node = choose_output(cfg.nodes, root, ctx);
  check_reachability(cfg.nodes, cfg.output_node, nodes_yaml, ctx);
  cfg.runner = read_runner(root["runner"], ctx);
  if (cfg.runner.keyframe_anchoring) check_anchor_solver(cfg.node(cfg.output_node), root["runner"], ctx);
  return cfg;
}

PipelineConfig load_pipeline_config(const std::string& path, host::PluginRegistry& registry) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the pipeline config (does the file exist?)");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_pipeline_config(ss.str(), path, registry);
}

}  // namespace lvo
