#pragma once
// Finds plugin libraries, loads them with Boost.DLL, checks their ABI and keeps their
// descriptors. Libraries stay loaded as long as any PluginInfo or instance refers to them.
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "lvo/sdk/abi.h"

namespace lvo::host {

struct LoadedLibrary;  // the Boost.DLL handle; defined in plugin_library.cpp

/// "projector", "frontend", "rejector", "solver" (the words used in YAML and the CLI).
const char* kind_name(lvo_plugin_kind kind);
/// Inverse of kind_name; returns 0 for an unknown word.
lvo_plugin_kind kind_from_name(const std::string& word);

/// One declared parameter, copied out of the library's descriptor.
struct ParamInfo {
  std::string name;
  lvo_param_type type = LVO_PARAM_DOUBLE;
  double default_number = 0.0;
  std::string default_string;
  double min_value = 0.0;
  double max_value = 0.0;
  std::vector<std::string> choices;  ///< STRING only; empty = any
  std::string unit;
  std::string doc;
};

/// One plugin of a loaded library.
struct PluginInfo {
  lvo_plugin_kind kind = 0;
  std::string name;
  std::string version;
  std::string description;
  std::string file;  ///< the library it came from
  std::vector<ParamInfo> params;
  const lvo_plugin_descriptor* descriptor = nullptr;  ///< valid while `library` is held
  std::shared_ptr<LoadedLibrary> library;
};

/// Validates a library file and returns its plugins. Throws ConfigError naming the file when
/// it cannot be loaded, has no entry point, a different ABI major or a newer ABI minor than
/// this host, or malformed descriptors.
std::vector<PluginInfo> load_plugin_library(const std::string& path);

class PluginRegistry {
 public:
  /// Search order: `config_dirs` (from the YAML plugin_dirs), then each entry of the
  /// LVO_PLUGIN_PATH environment variable (':'-separated), then the build tree's and the install
  /// prefix's plugin folder. Missing folders are skipped.
  static std::vector<std::string> search_dirs(const std::vector<std::string>& config_dirs);

  /// Loads every shared library in the folders, in order. Libraries that are refused (bad ABI,
  /// no entry point) and plugins whose kind+name an earlier library already provides (first
  /// in search order wins) are recorded in problems(), not fatal: a configuration fails only if
  /// it asks for a plugin that is missing (and its error then lists these problems).
  void load_directories(const std::vector<std::string>& dirs);
  /// Loads one library; a refusal is recorded in problems() and also returned as false.
  bool load_file(const std::string& path);

  /// The plugin, or nullptr.
  const PluginInfo* find(lvo_plugin_kind kind, const std::string& name) const;
  std::vector<const PluginInfo*> all() const;
  std::vector<std::string> names(lvo_plugin_kind kind) const;
  /// Human-readable reasons libraries were refused, each naming the file(s).
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::deque<PluginInfo> plugins_;  // deque: pointers handed out stay valid as plugins are added
  std::vector<std::string> loaded_paths_;  // canonical paths, to load each file once
  std::vector<std::string> problems_;
};

}  // namespace lvo::host
