#pragma once
// Host-side owners of plugin instances. Each holds the library handle as its FIRST member, so
// the instance is destroyed (by the plugin's own destroy()) before the library can be unloaded.
#include <memory>
#include <string>
#include <vector>

#include "lvo/host/plugin_registry.hpp"
#include "lvo/sdk/abi.h"

namespace lvo::host {

/// Owned parameter values ready for create(): strings are kept alive here.
class ParamValues {
 public:
  void set_bool(const std::string& name, bool v);
  void set_int(const std::string& name, int64_t v);
  void set_double(const std::string& name, double v);
  void set_string(const std::string& name, const std::string& v);
  /// The C array create() takes; valid until this object changes.
  const std::vector<lvo_param_value>& values() const;
  /// "name=value" pairs, for logs and diagnostics.
  std::string describe() const;

 private:
  struct Entry {
    std::string name;
    lvo_param_type type;
    int64_t i = 0;
    double d = 0.0;
    std::string s;
  };
  Entry& slot(const std::string& name);
  std::vector<Entry> entries_;
  mutable std::vector<lvo_param_value> c_values_;
};

/// Common part: owns the library reference and the lvo_instance, maps statuses to exceptions.
class PluginInstance {
 public:
  PluginInstance(const PluginInfo& info, const ParamValues& params);
  virtual ~PluginInstance();
  PluginInstance(const PluginInstance&) = delete;
  PluginInstance& operator=(const PluginInstance&) = delete;

  const std::string& name() const { return name_; }
  void reset();

 protected:
  /// Throws StepFailure (LVO_ERROR_INSUFFICIENT_DATA), InputError (LVO_ERROR_MISSING_CHANNEL)
  /// or PluginError (anything else) with the plugin's last_error().
  void check(lvo_status status, const char* operation) const;
  const void* vtable() const { return instance_.vtable; }
  void* self() const { return instance_.self; }

 private:
  std::shared_ptr<LoadedLibrary> library_;  // first member: destroyed last
  lvo_instance instance_{};
  std::string name_;
  const lvo_instance_base_vtable* base_ = nullptr;
};

class ProjectorInstance : public PluginInstance {
 public:
  using PluginInstance::PluginInstance;
  /// Outputs point into plugin memory valid until the next call.
  void project(const lvo_scan_view& scan, lvo_image_view& image, lvo_image_view& mask);
};

class FrontendInstance : public PluginInstance {
 public:
  using PluginInstance::PluginInstance;
  void match(const lvo_frame_view& prev, const lvo_frame_view& cur, const lvo_motion_hint* hint,
             lvo_correspondences_2d_out& out);
  /// True if the plugin has the optional ABI 1.1 prepare() (older plugins do not).
  bool has_prepare() const;
  /// Per-frame work ahead of match(); may run on another thread than match(). No-op without it.
  void prepare(const lvo_frame_view& frame);
};

class RejectorInstance : public PluginInstance {
 public:
  using PluginInstance::PluginInstance;
  void reject(const lvo_reject_input& input, lvo_inliers_out& out);
};

class SolverInstance : public PluginInstance {
 public:
  using PluginInstance::PluginInstance;
  void solve(const lvo_solve_input& input, lvo_pose_out& out);
};

}  // namespace lvo::host
