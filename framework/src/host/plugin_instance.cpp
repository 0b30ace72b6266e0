#include "lvo/host/plugin_instance.hpp"

#include <sstream>

#include "host/loaded_library.hpp"
#include "lvo/errors.hpp"

namespace lvo::host {

// ---- ParamValues ---------------------------------------------------------------------------

ParamValues::Entry& ParamValues::slot(const std::string& name) {
  for (Entry& e : entries_)
    if (e.name == name) return e;
  entries_.push_back(Entry{name, LVO_PARAM_DOUBLE, 0, 0.0, {}});
  return entries_.back();
}

void ParamValues::set_bool(const std::string& name, bool v) {
  Entry& e = slot(name);
  e.type = LVO_PARAM_BOOL;
  e.i = v ? 1 : 0;
}
void ParamValues::set_int(const std::string& name, int64_t v) {
  Entry& e = slot(name);
  e.type = LVO_PARAM_INT;
  e.i = v;
}
void ParamValues::set_double(const std::string& name, double v) {
  Entry& e = slot(name);
  e.type = LVO_PARAM_DOUBLE;
  e.d = v;
}
void ParamValues::set_string(const std::string& name, const std::string& v) {
  Entry& e = slot(name);
  e.type = LVO_PARAM_STRING;
  e.s = v;
}

const std::vector<lvo_param_value>& ParamValues::values() const {
  c_values_.clear();
  for (const Entry& e : entries_)
    c_values_.push_back(lvo_param_value{e.name.c_str(), e.type, e.i, e.d, e.s.c_str()});
  return c_values_;
}

std::string ParamValues::describe() const {
  std::ostringstream os;
  for (size_t k = 0; k < entries_.size(); ++k) {
    const Entry& e = entries_[k];
    if (k) os << ' ';
    os << e.name << '=';
    switch (e.type) {
      case LVO_PARAM_BOOL: os << (e.i ? "true" : "false"); break;
      case LVO_PARAM_INT: os << e.i; break;
      case LVO_PARAM_DOUBLE: os << e.d; break;
      default: os << e.s; break;
    }
  }
  return os.str();
}

// ---- PluginInstance --------------------------------------------------------------------------

namespace {
/// Smallest vtable of ABI 1.0 for a kind: the host calls nothing beyond it.
uint32_t vtable_size(lvo_plugin_kind kind) {
  switch (kind) {
    case LVO_KIND_PROJECTOR: return sizeof(lvo_projector_vtable);
    case LVO_KIND_FEATURE_FRONTEND: return offsetof(lvo_frontend_vtable, prepare);  // prepare: ABI 1.1
    case LVO_KIND_OUTLIER_REJECTOR: return sizeof(lvo_rejector_vtable);
    default: return sizeof(lvo_solver_vtable);
  }
}
}  // namespace

PluginInstance::PluginInstance(const PluginInfo& info, const ParamValues& params)
    : library_(info.library), name_(std::string(kind_name(info.kind)) + " '" + info.name + "'") {
  const auto& values = params.values();
  char error[1024] = {0};
  instance_.struct_size = sizeof(lvo_instance);
  const lvo_status status = info.descriptor->create(values.data(), static_cast<uint32_t>(values.size()), &instance_,
                                                    error, sizeof(error));
  if (status != LVO_OK || !instance_.self || !instance_.vtable) {
    instance_ = {};
    throw ConfigError(info.file + ": " + name_ + ": create failed (status " + std::to_string(status) +
                      "): " + (error[0] ? error : "no message"));
  }
  base_ = static_cast<const lvo_instance_base_vtable*>(instance_.vtable);
  if (base_->struct_size < vtable_size(info.kind) || !base_->destroy || !base_->last_error) {
    instance_ = {};  // cannot destroy safely without a destroy function: leak rather than crash
    throw ConfigError(info.file + ": " + name_ + ": returned a malformed function table");
  }
}

PluginInstance::~PluginInstance() {
  if (instance_.self && base_) base_->destroy(instance_.self);
}

void PluginInstance::reset() {
  if (base_->reset) check(base_->reset(instance_.self), "reset");
}

void PluginInstance::check(lvo_status status, const char* operation) const {
  if (status == LVO_OK) return;
  const char* message = base_->last_error(instance_.self);
  const std::string text = name_ + " " + operation + ": " + (message && *message ? message : "failed without a message");
  switch (status) {
    case LVO_ERROR_INSUFFICIENT_DATA: throw StepFailure(text);
    case LVO_ERROR_MISSING_CHANNEL: throw InputError(text);
    default: throw PluginError(text + " (status " + std::to_string(status) + ")");
  }
}

// ---- kinds -----------------------------------------------------------------------------------

void ProjectorInstance::project(const lvo_scan_view& scan, lvo_image_view& image, lvo_image_view& mask) {
  image = lvo_image_view{sizeof(lvo_image_view), 0, 0, 0, 0, nullptr};
  mask = image;
  check(static_cast<const lvo_projector_vtable*>(vtable())->project(self(), &scan, &image, &mask), "project");
}

void FrontendInstance::match(const lvo_frame_view& prev, const lvo_frame_view& cur, const lvo_motion_hint* hint,
                             lvo_correspondences_2d_out& out) {
  out = lvo_correspondences_2d_out{};
  out.struct_size = sizeof(lvo_correspondences_2d_out);
  check(static_cast<const lvo_frontend_vtable*>(vtable())->match(self(), &prev, &cur, hint, &out), "match");
}

bool FrontendInstance::has_prepare() const {
  const auto* vt = static_cast<const lvo_frontend_vtable*>(vtable());
  return LVO_HAS_FIELD(&vt->base, lvo_frontend_vtable, prepare) && vt->prepare != nullptr;
}

void FrontendInstance::prepare(const lvo_frame_view& frame) {
  if (!has_prepare()) return;
  check(static_cast<const lvo_frontend_vtable*>(vtable())->prepare(self(), &frame), "prepare");
}

void RejectorInstance::reject(const lvo_reject_input& input, lvo_inliers_out& out) {
  out = lvo_inliers_out{};
  out.struct_size = sizeof(lvo_inliers_out);
  check(static_cast<const lvo_rejector_vtable*>(vtable())->reject(self(), &input, &out), "reject");
}

void SolverInstance::solve(const lvo_solve_input& input, lvo_pose_out& out) {
  out = lvo_pose_out{};
  out.struct_size = sizeof(lvo_pose_out);
  check(static_cast<const lvo_solver_vtable*>(vtable())->solve(self(), &input, &out), "solve");
}

}  // namespace lvo::host
