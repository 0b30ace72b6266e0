// Loading one plugin library and checking it against the ABI rules of abi.h.
#include <cmath>
#include <sstream>

#include <boost/dll/shared_library.hpp>
#include <dlfcn.h>

#include "host/loaded_library.hpp"
#include "lvo/errors.hpp"
#include "lvo/host/plugin_registry.hpp"

namespace lvo::host {

const char* kind_name(lvo_plugin_kind kind) {
  switch (kind) {
    case LVO_KIND_PROJECTOR: return "projector";
    case LVO_KIND_FEATURE_FRONTEND: return "frontend";
    case LVO_KIND_OUTLIER_REJECTOR: return "rejector";
    case LVO_KIND_POSE_SOLVER: return "solver";
    default: return "unknown";
  }
}

lvo_plugin_kind kind_from_name(const std::string& word) {
  for (lvo_plugin_kind k : {LVO_KIND_PROJECTOR, LVO_KIND_FEATURE_FRONTEND, LVO_KIND_OUTLIER_REJECTOR, LVO_KIND_POSE_SOLVER})
    if (word == kind_name(k)) return k;
  return 0;
}

namespace {

std::string str_or_empty(const char* s) { return s ? s : ""; }

/// Boost.DLL reports a failed load as a bare errno text; the dynamic loader knows the real
/// reason (e.g. "undefined symbol: ..."), so ask it again.
std::string loader_message(const std::string& path, const std::string& fallback) {
  ::dlerror();
  if (void* h = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL)) {
    ::dlclose(h);
    return fallback;
  }
  const char* why = ::dlerror();
  return why ? why : fallback;
}

std::vector<std::string> split_choices(const char* choices) {
  std::vector<std::string> out;
  if (!choices) return out;
  std::stringstream ss(choices);
  for (std::string item; std::getline(ss, item, '|');)
    if (!item.empty()) out.push_back(item);
  return out;
}

ParamInfo read_param(const lvo_param_desc& d, const std::string& where) {
  if (d.struct_size < sizeof(lvo_param_desc) || !d.name || !*d.name)
    throw ConfigError(where + ": malformed parameter descriptor (struct_size " + std::to_string(d.struct_size) + ")");
  if (d.type < LVO_PARAM_BOOL || d.type > LVO_PARAM_STRING)
    throw ConfigError(where + ": parameter '" + d.name + "' has unknown type " + std::to_string(d.type));
  ParamInfo p;
  p.name = d.name;
  p.type = d.type;
  p.default_number = d.default_number;
  p.default_string = str_or_empty(d.default_string);
  p.min_value = d.min_value;
  p.max_value = d.max_value;
  p.choices = split_choices(d.choices);
  p.unit = str_or_empty(d.unit);
  p.doc = str_or_empty(d.doc);
  return p;
}

PluginInfo read_plugin(const lvo_plugin_descriptor* d, const std::string& path, const std::shared_ptr<LoadedLibrary>& lib) {
  if (!d || d->struct_size < sizeof(lvo_plugin_descriptor) || !d->name || !*d->name || !d->create)
    throw ConfigError(path + ": malformed plugin descriptor (null, too small, unnamed or without create)");
  PluginInfo info;
  info.kind = d->kind;
  if (std::string(kind_name(d->kind)) == "unknown")
    throw ConfigError(path + ": plugin '" + d->name + "' has unknown kind " + std::to_string(d->kind));
  info.name = d->name;
  info.version = str_or_empty(d->version);
  info.description = str_or_empty(d->description);
  info.file = path;
  const std::string where = path + ": plugin '" + info.name + "'";
  for (uint32_t i = 0; i < d->param_count; ++i) info.params.push_back(read_param(d->params[i], where));
  info.descriptor = d;
  info.library = lib;
  return info;
}

}  // namespace

std::vector<PluginInfo> load_plugin_library(const std::string& path) {
  auto lib = std::make_shared<LoadedLibrary>();
  lib->path = path;
  boost::dll::fs::error_code ec;
  // RTLD_LOCAL: a plugin's symbols never satisfy another plugin's; RTLD_NOW: fail here, not mid-run.
  lib->handle.load(path, boost::dll::load_mode::rtld_local | boost::dll::load_mode::rtld_now, ec);
  if (ec) throw ConfigError(path + ": cannot load shared library: " + loader_message(path, ec.message()));
  if (!lib->handle.has(LVO_PLUGIN_ENTRY_POINT))
    throw ConfigError(path + ": not a lidarvo plugin: no exported entry point '" LVO_PLUGIN_ENTRY_POINT
                      "' (use LVO_PLUGIN_LIBRARY from lvo/sdk/plugin.hpp)");
  auto entry = lib->handle.get<const lvo_library_descriptor*()>(LVO_PLUGIN_ENTRY_POINT);
  const lvo_library_descriptor* desc = entry();
  if (!desc || desc->struct_size < sizeof(lvo_library_descriptor))
    throw ConfigError(path + ": entry point returned a null or truncated library descriptor");
  const std::string host_abi = std::to_string(LVO_ABI_MAJOR) + "." + std::to_string(LVO_ABI_MINOR);
  const std::string lib_abi = std::to_string(desc->abi_major) + "." + std::to_string(desc->abi_minor);
  if (desc->abi_major != LVO_ABI_MAJOR)
    throw ConfigError(path + ": ABI major version mismatch: library built for ABI " + lib_abi + ", host has ABI " +
                      host_abi + " (rebuild the plugin against this SDK)");
  if (desc->abi_minor > LVO_ABI_MINOR)
    throw ConfigError(path + ": library needs a newer host: built for ABI " + lib_abi + ", host has ABI " + host_abi +
                      " (update lidarvo or rebuild the plugin against this SDK)");
  if (desc->plugin_count > 0 && !desc->plugins) throw ConfigError(path + ": library descriptor lists plugins but the array is null");
  lib->descriptor = desc;
  std::vector<PluginInfo> out;
  for (uint32_t i = 0; i < desc->plugin_count; ++i) out.push_back(read_plugin(desc->plugins[i], path, lib));
  return out;
}

}  // namespace lvo::host
