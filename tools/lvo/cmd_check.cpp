#include <cstdio>

#include "args.hpp"
#include "commands.hpp"
#include "lvo/graph/pipeline_config.hpp"
#include "lvo/pipeline/pipeline.hpp"

namespace lvo::cli {

int cmd_check(const std::vector<std::string>& argv) {
  static const std::vector<OptionSpec> specs = {{"help", 'h', false, "this help", ""}};
  const Args args(argv, specs);
  if (args.has("help") || args.positionals().empty()) {
    std::printf("usage: lvo check CONFIG...\n\nValidates each pipeline YAML completely (plugins, kinds, ports, params,\n"
                "acyclic graph) and creates its plugin instances, without reading any input.\n");
    return args.has("help") ? 0 : 2;
  }
  for (const std::string& path : args.positionals()) {
    host::PluginRegistry registry;
    const PipelineConfig config = load_pipeline_config(path, registry);
    Pipeline pipeline(config);  // plugins validate their own parameter combinations in create()
    std::printf("%s: ok (", path.c_str());
    for (size_t i = 0; i < config.nodes.size(); ++i) {
      const NodeConfig& n = config.nodes[i];
      std::printf("%s%s=%s", i ? ", " : "", n.name.c_str(), n.plugin.empty() ? node_kind_name(n.kind) : n.plugin.c_str());
    }
    std::printf(")\n");
  }
  return 0;
}

}  // namespace lvo::cli

LVO_REGISTER_COMMAND("check", lvo::cli::cmd_check, "validate pipeline configs without running them");
