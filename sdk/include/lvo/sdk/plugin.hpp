// Header-only C++ wrapper compiled INTO a plugin library. It turns a plain C++ class into the
// C descriptors and function tables of abi.h, and turns exceptions into status codes + messages
// so that no exception ever crosses the library boundary.
//
// A plugin is a class deriving from one of Projector, FeatureFrontend, OutlierRejector,
// PoseSolver with:
//   static constexpr const char* kName, kVersion, kDescription;
//   static std::vector<lvo::sdk::ParamSpec> parameters();
//   explicit MyPlugin(const lvo::sdk::Params& params);
// and the library exports its plugins with
//   LVO_PLUGIN_LIBRARY("my_library", lvo::sdk::describe<MyPlugin>(), ...)
// See sdk/examples/ for a complete out-of-tree plugin.
#pragma once

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "lvo/sdk/abi.h"

namespace lvo::sdk {

// ------------------------------------------------------------------------------------------
// Errors a plugin throws; the trampolines map them to status codes.

/// Base: carries the status code reported to the host.
class Error : public std::runtime_error {
 public:
  Error(lvo_status status, const std::string& message) : std::runtime_error(message), status_(status) {}
  lvo_status status() const { return status_; }

 private:
  lvo_status status_;
};

/// Not enough data for a result this frame (too few features/inliers, degenerate geometry).
struct InsufficientData : Error {
  explicit InsufficientData(const std::string& m) : Error(LVO_ERROR_INSUFFICIENT_DATA, m) {}
};
/// The input breaks the contract (wrong format, sizes disagree).
struct InvalidInput : Error {
  explicit InvalidInput(const std::string& m) : Error(LVO_ERROR_INVALID_INPUT, m) {}
};
/// A parameter value cannot be used (thrown from a constructor).
struct BadParameter : Error {
  explicit BadParameter(const std::string& m) : Error(LVO_ERROR_BAD_PARAMETER, m) {}
};
/// The scan lacks a channel this plugin needs.
struct MissingChannel : Error {
  explicit MissingChannel(const std::string& m) : Error(LVO_ERROR_MISSING_CHANNEL, m) {}
};

// ------------------------------------------------------------------------------------------
// Parameter schema and values.

/// Declaration of one parameter (converted to lvo_param_desc). Units belong in `unit` and the
/// name (e.g. max_range_m); `doc` says what it does.
struct ParamSpec {
  std::string name;
  lvo_param_type type = LVO_PARAM_DOUBLE;
  double default_number = 0.0;
  std::string default_string;
  double min_value = -std::numeric_limits<double>::infinity();
  double max_value = std::numeric_limits<double>::infinity();
  std::string choices;  // STRING: "a|b|c", empty = any
  std::string unit;
  std::string doc;

  static ParamSpec Double(std::string name, double def, double lo, double hi, std::string unit, std::string doc) {
    return {std::move(name), LVO_PARAM_DOUBLE, def, {}, lo, hi, {}, std::move(unit), std::move(doc)};
  }
  static ParamSpec Int(std::string name, int64_t def, int64_t lo, int64_t hi, std::string unit, std::string doc) {
    return {std::move(name), LVO_PARAM_INT, static_cast<double>(def), {}, static_cast<double>(lo),
            static_cast<double>(hi), {}, std::move(unit), std::move(doc)};
  }
  static ParamSpec Bool(std::string name, bool def, std::string doc) {
    return {std::move(name), LVO_PARAM_BOOL, def ? 1.0 : 0.0, {}, 0.0, 1.0, {}, "", std::move(doc)};
  }
  static ParamSpec String(std::string name, std::string def, std::string choices, std::string doc) {
    return {std::move(name), LVO_PARAM_STRING, 0.0, std::move(def), 0.0, 0.0, std::move(choices), "", std::move(doc)};
  }
};

/// Read-only access to the values the host passed to create(). The host has already validated
/// types and bounds and filled in defaults; a missing name is a programming error (BadParameter).
class Params {
 public:
  Params(const lvo_param_value* values, uint32_t count) : values_(values), count_(count) {}

  double get_double(const char* name) const {
    const lvo_param_value& v = find(name);
    return v.type == LVO_PARAM_DOUBLE ? v.double_value : static_cast<double>(v.int_value);
  }
  int64_t get_int(const char* name) const { return find(name, LVO_PARAM_INT).int_value; }
  bool get_bool(const char* name) const { return find(name, LVO_PARAM_BOOL).int_value != 0; }
  std::string get_string(const char* name) const {
    const char* s = find(name, LVO_PARAM_STRING).string_value;
    return s ? s : "";
  }

 private:
  const lvo_param_value& find(const char* name, lvo_param_type type = 0) const {
    for (uint32_t i = 0; i < count_; ++i) {
      if (values_[i].name && std::strcmp(values_[i].name, name) == 0) {
        if (type != 0 && values_[i].type != type)
          throw BadParameter(std::string("parameter '") + name + "' has an unexpected type");
        return values_[i];
      }
    }
    throw BadParameter(std::string("parameter '") + name + "' was not passed by the host");
  }
  const lvo_param_value* values_;
  uint32_t count_;
};

// ------------------------------------------------------------------------------------------
// Base classes, one per plugin kind.

class Instance {
 public:
  virtual ~Instance() = default;
  /// Forget state kept across frames.
  virtual void reset() {}
  std::string last_error_;  // owned by the instance, returned by last_error()
};

class Projector : public Instance {
 public:
  static constexpr lvo_plugin_kind kKind = LVO_KIND_PROJECTOR;
  /// Fill image and mask views with buffers owned by this instance.
  virtual void project(const lvo_scan_view& scan, lvo_image_view& image, lvo_image_view& mask) = 0;
};

class FeatureFrontend : public Instance {
 public:
  static constexpr lvo_plugin_kind kKind = LVO_KIND_FEATURE_FRONTEND;
  /// Fill `out` with correspondences prev -> cur held by this instance. `hint` may be null.
  virtual void match(const lvo_frame_view& prev, const lvo_frame_view& cur, const lvo_motion_hint* hint,
                     lvo_correspondences_2d_out& out) = 0;
  /// Optional (ABI 1.1): the per-frame work that needs no other frame (detect, describe, build a
  /// pyramid) for `frame`, ahead of the match() that uses it. A pipelined host calls it on its
  /// projecting thread, concurrently with match() of an earlier frame (never with itself, reset()
  /// or destroy()), so guard what both touch. Keep copies, not the frame's buffers (valid only
  /// during the call). match() must give the same result whether or not prepare() ran, i.e. it
  /// computes what it does not find. An exception here is not reported (last_error belongs to
  /// match()): the frame is just not prepared, and the match() that needs it reports the error.
  virtual void prepare(const lvo_frame_view& frame) { (void)frame; }
};

class OutlierRejector : public Instance {
 public:
  static constexpr lvo_plugin_kind kKind = LVO_KIND_OUTLIER_REJECTOR;
  virtual void reject(const lvo_reject_input& input, lvo_inliers_out& out) = 0;
};

class PoseSolver : public Instance {
 public:
  static constexpr lvo_plugin_kind kKind = LVO_KIND_POSE_SOLVER;
  virtual void solve(const lvo_solve_input& input, lvo_pose_out& out) = 0;
};

// ------------------------------------------------------------------------------------------
// Trampolines: C function pointers that call the C++ object and catch everything.

namespace detail {

template <class F>
lvo_status guarded(Instance* self, F&& body) noexcept {
  try {
    self->last_error_.clear();
    body();
    return LVO_OK;
  } catch (const Error& e) {
    self->last_error_ = e.what();
    return e.status();
  } catch (const std::exception& e) {
    self->last_error_ = e.what();
    return LVO_ERROR_GENERIC;
  } catch (...) {
    self->last_error_ = "unknown exception";
    return LVO_ERROR_GENERIC;
  }
}

inline lvo_status null_argument(Instance* self, const char* what) noexcept {
  try {
    self->last_error_ = std::string("null argument: ") + what;
  } catch (...) {
  }
  return LVO_ERROR_INVALID_INPUT;
}

template <class T>
struct Trampolines {
  static T* obj(void* self) { return static_cast<T*>(self); }
  static void destroy(void* self) noexcept { delete obj(self); }
  static const char* last_error(void* self) noexcept { return obj(self)->last_error_.c_str(); }
  static lvo_status reset(void* self) noexcept {
    return guarded(obj(self), [&] { obj(self)->reset(); });
  }
  static lvo_instance_base_vtable base(uint32_t vtable_size) { return {vtable_size, &destroy, &last_error, &reset}; }

  static lvo_status project(void* self, const lvo_scan_view* scan, lvo_image_view* image, lvo_image_view* mask) noexcept {
    if (!scan || !image || !mask) return null_argument(obj(self), "project(scan, image_out, mask_out)");
    return guarded(obj(self), [&] { obj(self)->project(*scan, *image, *mask); });
  }
  static lvo_status match(void* self, const lvo_frame_view* prev, const lvo_frame_view* cur,
                          const lvo_motion_hint* hint, lvo_correspondences_2d_out* out) noexcept {
    if (!prev || !cur || !out) return null_argument(obj(self), "match(prev, cur, out)");
    return guarded(obj(self), [&] { obj(self)->match(*prev, *cur, hint, *out); });
  }
  // Runs concurrently with match(), which owns last_error_: nothing is written there (see
  // FeatureFrontend::prepare), a failure only leaves the frame unprepared.
  static lvo_status prepare(void* self, const lvo_frame_view* frame) noexcept {
    if (!frame) return LVO_ERROR_INVALID_INPUT;
    try {
      obj(self)->prepare(*frame);
    } catch (...) {
    }
    return LVO_OK;
  }
  static lvo_status reject(void* self, const lvo_reject_input* in, lvo_inliers_out* out) noexcept {
    if (!in || !out) return null_argument(obj(self), "reject(input, out)");
    return guarded(obj(self), [&] { obj(self)->reject(*in, *out); });
  }
  static lvo_status solve(void* self, const lvo_solve_input* in, lvo_pose_out* out) noexcept {
    if (!in || !out) return null_argument(obj(self), "solve(input, out)");
    return guarded(obj(self), [&] { obj(self)->solve(*in, *out); });
  }

  static const void* vtable() {
    if constexpr (std::is_base_of_v<Projector, T>) {
      static const lvo_projector_vtable vt{base(sizeof(lvo_projector_vtable)), &project};
      return &vt;
    } else if constexpr (std::is_base_of_v<FeatureFrontend, T>) {
      static const lvo_frontend_vtable vt{base(sizeof(lvo_frontend_vtable)), &match, &prepare};
      return &vt;
    } else if constexpr (std::is_base_of_v<OutlierRejector, T>) {
      static const lvo_rejector_vtable vt{base(sizeof(lvo_rejector_vtable)), &reject};
      return &vt;
    } else {
      static_assert(std::is_base_of_v<PoseSolver, T>, "a plugin derives from one of the four kinds");
      static const lvo_solver_vtable vt{base(sizeof(lvo_solver_vtable)), &solve};
      return &vt;
    }
  }

  static void write_error(char* buf, size_t cap, const char* msg) noexcept {
    if (!buf || cap == 0) return;
    std::strncpy(buf, msg, cap - 1);
    buf[cap - 1] = '\0';
  }

  static lvo_status create(const lvo_param_value* values, uint32_t count, lvo_instance* out, char* err,
                           size_t cap) noexcept {
    if (!out) {
      write_error(err, cap, "create: null output");
      return LVO_ERROR_INVALID_INPUT;
    }
    try {
      T* instance = new T(Params(values, count));
      out->self = instance;
      out->vtable = vtable();
      return LVO_OK;
    } catch (const Error& e) {
      write_error(err, cap, e.what());
      return e.status();
    } catch (const std::exception& e) {
      write_error(err, cap, e.what());
      return LVO_ERROR_GENERIC;
    } catch (...) {
      write_error(err, cap, "unknown exception in create");
      return LVO_ERROR_GENERIC;
    }
  }
};

/// Keeps the C descriptor and the storage its pointers refer to together (static per plugin).
struct DescriptorStorage {
  std::vector<ParamSpec> specs;
  std::vector<lvo_param_desc> descs;
  lvo_plugin_descriptor descriptor{};
};

}  // namespace detail

/// The C descriptor of plugin class T (static storage inside the plugin library).
template <class T>
const lvo_plugin_descriptor* describe() {
  static const detail::DescriptorStorage storage = [] {
    detail::DescriptorStorage s;
    s.specs = T::parameters();
    for (const ParamSpec& p : s.specs) {
      lvo_param_desc d{};
      d.struct_size = sizeof(lvo_param_desc);
      d.name = p.name.c_str();
      d.type = p.type;
      d.default_number = p.default_number;
      d.default_string = p.default_string.c_str();
      d.min_value = p.min_value;
      d.max_value = p.max_value;
      d.choices = p.choices.empty() ? nullptr : p.choices.c_str();
      d.unit = p.unit.c_str();
      d.doc = p.doc.c_str();
      s.descs.push_back(d);
    }
    s.descriptor.struct_size = sizeof(lvo_plugin_descriptor);
    s.descriptor.kind = T::kKind;
    s.descriptor.name = T::kName;
    s.descriptor.version = T::kVersion;
    s.descriptor.description = T::kDescription;
    s.descriptor.params = s.descs.data();
    s.descriptor.param_count = static_cast<uint32_t>(s.descs.size());
    s.descriptor.create = &detail::Trampolines<T>::create;
    return s;
  }();
  return &storage.descriptor;
}

// ------------------------------------------------------------------------------------------
// Small helpers for filling outputs.

/// A view of a contiguous single-channel buffer owned by the caller.
template <class Pixel>
lvo_image_view make_image_view(const Pixel* data, int width, int height) {
  static_assert(std::is_same_v<Pixel, uint8_t> || std::is_same_v<Pixel, uint16_t> || std::is_same_v<Pixel, float>);
  lvo_image_view v{};
  v.struct_size = sizeof(lvo_image_view);
  v.width = width;
  v.height = height;
  v.stride_bytes = static_cast<int32_t>(width * sizeof(Pixel));
  v.format = std::is_same_v<Pixel, uint8_t> ? LVO_PIXEL_U8 : std::is_same_v<Pixel, uint16_t> ? LVO_PIXEL_U16 : LVO_PIXEL_F32;
  v.data = data;
  return v;
}

inline void set_identity(double T[16]) {
  for (int i = 0; i < 16; ++i) T[i] = (i % 5 == 0) ? 1.0 : 0.0;
}

}  // namespace lvo::sdk

/// Exports the library's entry point listing its plugins:
///   LVO_PLUGIN_LIBRARY("frontend_orb", lvo::sdk::describe<OrbFrontend>())
#define LVO_PLUGIN_LIBRARY(LIBRARY_NAME, ...)                                                   \
  extern "C" LVO_PLUGIN_EXPORT const lvo_library_descriptor* lvo_plugin_library(void) {         \
    static const lvo_plugin_descriptor* const lvo_plugins_[] = {__VA_ARGS__};                   \
    static const lvo_library_descriptor lvo_library_{                                           \
        sizeof(lvo_library_descriptor), LVO_ABI_MAJOR, LVO_ABI_MINOR, LIBRARY_NAME, lvo_plugins_, \
        static_cast<uint32_t>(sizeof(lvo_plugins_) / sizeof(lvo_plugins_[0]))};                 \
    return &lvo_library_;                                                                        \
  }
