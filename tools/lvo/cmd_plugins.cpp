#include <cmath>
#include <cstdio>

#include "args.hpp"
#include "commands.hpp"
#include "lvo/errors.hpp"
#include "lvo/host/plugin_registry.hpp"
#include "lvo/graph/param_text.hpp"

namespace lvo::cli {

namespace {

void describe(const host::PluginInfo& p) {
  std::printf("%s %s %s\n  %s\n  file: %s\n", host::kind_name(p.kind), p.name.c_str(), p.version.c_str(),
              p.description.c_str(), p.file.c_str());
  if (p.params.empty()) {
    std::printf("  parameters: none\n");
    return;
  }
  std::printf("  parameters:\n");
  for (const host::ParamInfo& q : p.params)
    std::printf("    %-28s %s, default %s\n      %s\n", q.name.c_str(), graph::describe_param_type(q).c_str(),
                graph::format_default(q).c_str(), q.doc.c_str());
}

}  // namespace

int cmd_plugins(const std::vector<std::string>& argv) {
  static const std::vector<OptionSpec> specs = {
      {"plugin-dir", 'p', true, "also search this folder first", "DIR"},
      {"help", 'h', false, "this help", ""},
  };
  const Args args(argv, specs);
  if (args.has("help")) {
    std::printf("usage: lvo plugins [-p DIR]            list every plugin found\n"
                "       lvo plugins describe NAME [KIND]  print a plugin's parameters\n\n"
                "Search order: -p DIR, $LVO_PLUGIN_PATH (':'-separated), the install and build plugin folders.\n");
    return 0;
  }
  std::vector<std::string> dirs;
  if (auto d = args.get("plugin-dir")) dirs.push_back(*d);
  host::PluginRegistry registry;
  registry.load_directories(host::PluginRegistry::search_dirs(dirs));
  const auto& pos = args.positionals();
  if (pos.empty()) {
    std::printf("%-10s %-14s %-8s %s\n", "KIND", "NAME", "VERSION", "FILE");
    for (const host::PluginInfo* p : registry.all())
      std::printf("%-10s %-14s %-8s %s\n", host::kind_name(p->kind), p->name.c_str(), p->version.c_str(), p->file.c_str());
    for (const std::string& problem : registry.problems()) std::fprintf(stderr, "refused: %s\n", problem.c_str());
    return 0;
  }
  if (pos[0] != "describe" || pos.size() < 2 || pos.size() > 3)
    throw UsageError{"expected `lvo plugins` or `lvo plugins describe NAME [KIND]`"};
  std::vector<std::string> names;
  int shown = 0;
  for (const host::PluginInfo* p : registry.all()) {
    names.push_back(p->name);
    if (p->name == pos[1] && (pos.size() < 3 || pos[2] == host::kind_name(p->kind))) {
      if (shown++) std::printf("\n");
      describe(*p);
    }
  }
  if (!shown) throw ConfigError("no plugin named '" + pos[1] + "'" + graph::suggestion(pos[1], names));
  return 0;
}

}  // namespace lvo::cli

LVO_REGISTER_COMMAND("plugins", lvo::cli::cmd_plugins, "list the plugins found, or `plugins describe NAME` for its parameters");
