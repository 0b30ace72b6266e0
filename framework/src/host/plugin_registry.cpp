// Plugin search path and the registry of loaded plugins.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <boost/dll/runtime_symbol_info.hpp>
#include <spdlog/spdlog.h>

#include "lvo/errors.hpp"
#include "lvo/host/plugin_registry.hpp"

namespace fs = std::filesystem;

namespace lvo::host {

namespace {

bool is_shared_library(const fs::path& p) {
  const std::string name = p.filename().string();
  return fs::is_regular_file(p) && (p.extension() == ".so" || name.find(".so.") != std::string::npos ||
                                    p.extension() == ".dylib" || p.extension() == ".dll");
}

std::string canonical_or_same(const std::string& path) {
  std::error_code ec;
  fs::path c = fs::canonical(path, ec);
  return ec ? path : c.string();
}

}  // namespace

std::vector<std::string> PluginRegistry::search_dirs(const std::vector<std::string>& config_dirs) {
  std::vector<std::string> dirs = config_dirs;
  if (const char* env = std::getenv("LVO_PLUGIN_PATH"); env && *env) {
    std::stringstream ss(env);
    for (std::string item; std::getline(ss, item, ':');)
      if (!item.empty()) dirs.push_back(item);
  }
  // The executable's own tree: <prefix>/bin/lvo next to <prefix>/<libdir>/lvo/plugins. The build
  // tree has the same layout (build/bin, build/lib/lvo/plugins), so this finds both; the baked-in
  // build folder is only the fallback for executables that live elsewhere.
  boost::dll::fs::error_code ec;
  const auto exe = boost::dll::program_location(ec);
  bool found_own = false;
  if (!ec) {
    const fs::path prefix = fs::path(exe.string()).parent_path().parent_path();
    for (const fs::path& p : {prefix / LVO_INSTALL_PLUGIN_SUBDIR, prefix / "lib" / "lvo" / "plugins"}) {
      std::error_code exists_ec;
      if (fs::is_directory(p, exists_ec)) {
        dirs.push_back(p.string());
        found_own = true;
      }
    }
  }
  if (!found_own) dirs.push_back(LVO_BUILD_PLUGIN_DIR);
  // Each folder once, first occurrence wins.
  std::vector<std::string> unique;
  for (const std::string& d : dirs) {
    const std::string c = canonical_or_same(d);
    if (std::find(unique.begin(), unique.end(), c) == unique.end()) unique.push_back(c);
  }
  return unique;
}

void PluginRegistry::load_directories(const std::vector<std::string>& dirs) {
  for (const std::string& dir : dirs) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir, ec))
      if (is_shared_library(entry.path())) files.push_back(entry.path());
    std::sort(files.begin(), files.end());  // deterministic order inside a folder
    for (const fs::path& f : files) load_file(f.string());
  }
}

bool PluginRegistry::load_file(const std::string& path) {
  const std::string canonical = canonical_or_same(path);
  if (std::find(loaded_paths_.begin(), loaded_paths_.end(), canonical) != loaded_paths_.end()) return true;
  std::vector<PluginInfo> found;
  try {
    found = load_plugin_library(canonical);
  } catch (const ConfigError& e) {
    problems_.push_back(e.what());
    spdlog::warn("plugin library refused: {}", e.what());
    return false;
  }
  loaded_paths_.push_back(canonical);
  bool all_accepted = true;
  for (PluginInfo& p : found) {
    if (const PluginInfo* existing = find(p.kind, p.name)) {
      const std::string msg = p.file + ": duplicate " + kind_name(p.kind) + " plugin '" + p.name + "': already provided by " +
                              existing->file + " (earlier in the search path); this one is ignored";
      problems_.push_back(msg);
      spdlog::warn("{}", msg);
      all_accepted = false;
      continue;
    }
    plugins_.push_back(std::move(p));
  }
  return all_accepted;
}

const PluginInfo* PluginRegistry::find(lvo_plugin_kind kind, const std::string& name) const {
  for (const PluginInfo& p : plugins_)
    if (p.kind == kind && p.name == name) return &p;
  return nullptr;
}

std::vector<const PluginInfo*> PluginRegistry::all() const {
  std::vector<const PluginInfo*> out;
  for (const PluginInfo& p : plugins_) out.push_back(&p);
  std::sort(out.begin(), out.end(), [](const PluginInfo* a, const PluginInfo* b) {
    return a->kind != b->kind ? a->kind < b->kind : a->name < b->name;
  });
  return out;
}

std::vector<std::string> PluginRegistry::names(lvo_plugin_kind kind) const {
  std::vector<std::string> out;
  for (const PluginInfo& p : plugins_)
    if (p.kind == kind) out.push_back(p.name);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace lvo::host
