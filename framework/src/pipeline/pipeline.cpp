// One scan through the graph: projectors -> frontends -> lift -> rejectors -> solver.
// Nodes run in topological order. A node whose inputs did not produce (first scan, a failed
// upstream step) is skipped; multi-input ports use whichever of their inputs produced, so one
// failing branch of a combined graph does not sink the step.
#include "lvo/pipeline/pipeline.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>

#include <spdlog/spdlog.h>

#include <Eigen/Geometry>

#include "graph/params.hpp"
#include "lvo/errors.hpp"
#include "lvo/lift.hpp"
#include "lvo/sdk/eigen.hpp"
#include "lvo/pipeline/deskew.hpp"
#include "lvo/pipeline/keyframe_anchor.hpp"
#include "pipeline/image_frame.hpp"
#include "pipeline/rotation_vector.hpp"

namespace lvo {

static_assert(sizeof(int) == sizeof(int32_t), "pixel_shift_by_row is passed to plugins as int32_t");

lvo_scan_view make_scan_view(const LidarScan& scan) {
  lvo_scan_view v{};
  v.struct_size = sizeof(lvo_scan_view);
  v.height = scan.height;
  v.width = scan.width;
  v.range_m = scan.range_m.data();
  v.signal = scan.has_signal() ? scan.signal.data() : nullptr;
  v.near_ir = scan.has_near_ir() ? scan.near_ir.data() : nullptr;
  v.reflectivity = scan.has_reflectivity() ? scan.reflectivity.data() : nullptr;
  v.xyz_m = scan.xyz_m.data();
  v.valid = scan.valid.data();
  v.column_timestamp_ns = scan.column_timestamp_ns.data();
  v.pixel_shift_by_row = scan.sensor ? reinterpret_cast<const int32_t*>(scan.sensor->pixel_shift_by_row.data()) : nullptr;
  v.udp_profile = scan.sensor ? to_string(scan.sensor->udp_profile) : "unknown";
  v.scan_index = scan.scan_index;
  return v;
}

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

/// Runtime state of one node.
struct NodeState {
  const NodeConfig* config = nullptr;
  std::unique_ptr<host::ProjectorInstance> projector;
  std::unique_ptr<host::FrontendInstance> frontend;
  std::unique_ptr<host::RejectorInstance> rejector;
  std::unique_ptr<host::SolverInstance> solver;
  LiftOptions lift_options;

  bool produced = false;  // output valid for the current scan
  // projector
  ImageFrame frame_prev, frame_cur;
  // frontend / lift / rejector / solver outputs (host-owned copies)
  std::vector<lvo_correspondence_2d> matches;
  std::vector<lvo_correspondence_3d> correspondences;  // lift output, or rejector's merged input
  std::vector<lvo_correspondence_3d> lift_scratch;     // one input's lifted matches (capacity reused)
  std::vector<uint32_t> lift_source;                   // match index of each lifted scratch entry
  std::vector<double> times_cur_s;                     // per correspondence: firing time of p_cur (deskew only)
  std::vector<uint32_t> inliers;
  bool has_model = false;
  double T_model[16] = {};
  lvo_pose_out pose{};
};

LiftOptions lift_options_of(const NodeConfig& n) {
  LiftOptions o;
  o.min_range_m = graph::param_number(n.params, "min_range_m");
  o.max_range_m = graph::param_number(n.params, "max_range_m");
  o.max_depth_jump_fraction = graph::param_number(n.params, "max_depth_jump_fraction");
  o.subpixel = graph::param_number(n.params, "subpixel") != 0.0;
  o.weight_reference_range_m = graph::param_number(n.params, "weight_reference_range_m");
  return o;
}

/// Seconds after the scan time at which the pixel under continuous coordinates (u, v) fired.
double firing_time_s(const LidarScan& scan, float u, float v) {
  const int row = std::clamp(static_cast<int>(std::floor(v)), 0, scan.height - 1);
  int col = static_cast<int>(std::floor(u)) % scan.width;
  if (col < 0) col += scan.width;
  return static_cast<double>(scan.pixel_timestamp_ns(row, col) - scan.timestamp_ns()) * 1e-9;
}

/// Fixed-lag smoothing's trust bounds on how far solving a step again may move it.
constexpr double kMaxSmoothingCorrectionM = 0.2;
constexpr double kMaxSmoothingCorrectionDeg = 2.0;

bool is_zero(const SweepVelocity& v) { return v.angular_rad_per_s.isZero(0.0) && v.linear_m_per_s.isZero(0.0); }

/// v's change within its sweep from the mean velocities of the sweeps after and before it, span_s
/// apart; R_after / R_before rotate those into v's frame.
void set_velocity_change(SweepVelocity& v, const Eigen::Matrix3d& R_after, const SweepVelocity& after,
                         const Eigen::Matrix3d& R_before, const SweepVelocity& before, double span_s) {
  v.angular_change_rad_per_s2 = (R_after * after.angular_rad_per_s - R_before * before.angular_rad_per_s) / span_s;
  v.linear_change_m_per_s2 = (R_after * after.linear_m_per_s - R_before * before.linear_m_per_s) / span_s;
}

/// The motion between two scans' pose times (lvo/pose_time.hpp) from the one between their
/// scan times: each end moved along its sweep (T_scan_pose) by the motion the solve assumed for
/// it (the velocity the reference was deskewed with; the current scan's deskew velocity plus the
/// solver's correction). Both motions are relative to the same fit, so a wrong level common to
/// both cancels.
Eigen::Matrix4d step_at_pose_times(const Eigen::Matrix4d& T_scan_pose_ref, const Eigen::Matrix4d& T_ref_cur,
                                   const Eigen::Matrix4d& T_scan_pose_cur) {
  return T_scan_pose_ref.inverse() * T_ref_cur * T_scan_pose_cur;
}

/// The deskew velocities of a solve's two scans into its input (lvo_solve_input documents them).
void set_deskew_velocities(lvo_solve_input& input, const SweepVelocity& prev, const SweepVelocity& cur) {
  for (int k = 0; k < 3; ++k) {
    input.deskew_velocity_cur[k] = cur.angular_rad_per_s[k];
    input.deskew_velocity_cur[3 + k] = cur.linear_m_per_s[k];
    input.deskew_velocity_prev[k] = prev.angular_rad_per_s[k];
    input.deskew_velocity_prev[3 + k] = prev.linear_m_per_s[k];
    input.deskew_change_cur[k] = cur.angular_change_rad_per_s2[k];
    input.deskew_change_cur[3 + k] = cur.linear_change_m_per_s2[k];
    input.deskew_change_prev[k] = prev.angular_change_rad_per_s2[k];
    input.deskew_change_prev[3 + k] = prev.linear_change_m_per_s2[k];
  }
}

/// `applied` plus the solver's continuous-time correction, if it made one.
SweepVelocity with_correction(SweepVelocity applied, const std::optional<SweepVelocity>& correction) {
  if (correction) {
    applied.angular_rad_per_s += correction->angular_rad_per_s;
    applied.linear_m_per_s += correction->linear_m_per_s;
  }
  return applied;
}

double rotation_angle_deg(const Eigen::Matrix3d& R) {
  const double c = std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

}  // namespace

struct ProjectedScan::Data {
  std::shared_ptr<const LidarScan> scan;
  std::vector<ImageFrame> frames;  // one per node; only projector nodes' are filled
  double project_ms = 0;
  double prepare_ms = 0;  // frontends' prepare() calls (counted as detection)
};

struct Pipeline::Impl {
  const PipelineConfig config;  // a copy: NodeState points into it
  std::vector<NodeState> nodes;
  // Matching reference: the previous scan, or with runner.keyframes the last keyframe.
  std::shared_ptr<const LidarScan> scan_ref;
  std::shared_ptr<const LidarScan> scan_last;         // the last scan stepped (deskewed if enabled)
  Eigen::Matrix4d T_ref_last = Eigen::Matrix4d::Identity();  // pose of the last scan in the reference frame
  Eigen::Matrix4d T_ref_last_at_pose_time = Eigen::Matrix4d::Identity();  // the same between their pose times
  bool last_becomes_reference = true;                // decided at the end of each step
  std::vector<std::shared_ptr<LidarScan>> deskew_buffers;  // recycled once nobody else holds them
  // Deskew bookkeeping (deskew.hpp). Scan-to-scan correspondences only see how the two scans'
  // sweep velocities DIFFER (bending both scans alike barely changes how they fit), so the
  // level is anchored by the step motion: the reference's sweep spans the time from it to the
  // next scan, so its velocity is that step's motion over dt.
  std::optional<SweepVelocity> velocity_last;        // estimated sweep velocity of the last scan
  SweepVelocity velocity_last_applied;               // what scan_last's xyz were deskewed with
  SweepVelocity velocity_ref_applied;                // what scan_ref's xyz were deskewed with
  std::optional<SweepVelocity> velocity_ref_anchor;  // step motion from the reference to the scan after it
  SweepVelocity velocity_cur_applied;                // what this step's scan was deskewed with
  // Raw (not deskewed) copies, for the second pass (solve_again_deskewed).
  std::shared_ptr<const LidarScan> scan_last_raw, scan_ref_raw;
  bool velocity_last_estimated = false, velocity_ref_estimated = false;  // was it deskewed with its own estimate
  std::optional<SweepVelocity> velocity_before_ref;  // mean velocity of the sweep before the reference's
  Eigen::Matrix3d R_before_ref = Eigen::Matrix3d::Identity();  // rotation from the reference's frame to that sweep's
  Eigen::Matrix3d R_ref_anchor = Eigen::Matrix3d::Identity();  // this step's rotation (with velocity_ref_anchor)
  std::optional<SweepVelocity> sweep_correction;     // the solver's continuous-time estimate, this step
  using DeskewResponse = Eigen::Matrix<double, 12, 18>;  // lvo_pose_out.deskew_response
  std::optional<DeskewResponse> deskew_response;      // the output solver's, this step
  // runner.keyframe_anchoring: a second instance of the output solver (seed: hint, rigid, no
  // features) registers the last scan against the anchor scan, as both were finally deskewed.
  std::unique_ptr<host::SolverInstance> anchor_solver;
  KeyframeAnchor anchor;
  struct AnchorScan {  // a scan as the anchor sees it
    std::shared_ptr<const LidarScan> scan;  // as referenced (deskewed with its own estimate if estimated)
    SweepVelocity applied;                  // what it was deskewed with
    bool estimated = false, has_step = false, ok = false, deskewed = false;
    Eigen::Matrix4d step = Eigen::Matrix4d::Identity();  // its output step from the scan before (pose times)
  };
  AnchorScan anchor_ref;  // the anchor itself (scan and deskew velocity)
  std::optional<AnchorScan> anchor_lagged;  // with fixed_lag_smoothing: the last scan, anchored once its step is final
  // runner.fixed_lag_smoothing: the last step as solved, to solve it again once the next is known.
  struct KeptStep {
    std::shared_ptr<const LidarScan> ref_raw, cur_raw;
    std::vector<std::vector<lvo_correspondence_2d>> matches;  // per node: the frontends' matches
    std::vector<char> matched;                                // per node: the frontend produced them
    Eigen::Matrix4d T_ref_cur = Eigen::Matrix4d::Identity();
    double dt_s = 0.0;
    lvo_motion_hint hint{};
    SweepVelocity ref_applied;                                   // what ref_raw was deskewed with
    SweepVelocity cur_applied;                                   // what cur_raw was deskewed with
    std::optional<SweepVelocity> cur_correction;                 // the solver's sweep correction for cur_raw
    std::optional<DeskewResponse> deskew_response;               // the solver's, for this step
    std::optional<SweepVelocity> velocity_before;              // mean velocity of the sweep before ref's (its frame)
    Eigen::Matrix3d R_before_ref = Eigen::Matrix3d::Identity();  // rotation of the step from that sweep's scan to ref
  };
  std::optional<KeptStep> kept_step;
  KeptStep spare_step;  // the buffers of the step kept before, refilled next scan (no allocation per scan)
  uint64_t next_frame_id = 1;  // only project() touches it
  std::mutex spare_mutex;      // project() and step() may run on different threads
  std::vector<std::vector<ImageFrame>> spare_frames;

  explicit Impl(const PipelineConfig& c) : config(c) {
    nodes.resize(c.nodes.size());
    for (size_t i = 0; i < c.nodes.size(); ++i) {
      const NodeConfig& n = c.nodes[i];
      NodeState& s = nodes[i];
      s.config = &n;
      switch (n.kind) {
        case NodeKind::Projector: s.projector = std::make_unique<host::ProjectorInstance>(*n.plugin_info, n.params); break;
        case NodeKind::Frontend: s.frontend = std::make_unique<host::FrontendInstance>(*n.plugin_info, n.params); break;
        case NodeKind::Lift: s.lift_options = lift_options_of(n); break;
        case NodeKind::Rejector: s.rejector = std::make_unique<host::RejectorInstance>(*n.plugin_info, n.params); break;
        case NodeKind::Solver: s.solver = std::make_unique<host::SolverInstance>(*n.plugin_info, n.params); break;
      }
    }
    if (c.runner.keyframe_anchoring) {
      const NodeConfig& out = c.node(c.output_node);
      host::ParamValues p = out.params;  // load_pipeline_config checked that it has these
      p.set_string("seed", "hint");
      p.set_bool("continuous_time", false);  // both scans are deskewed with their own estimates
      p.set_double("feature_weight", 0.0);
      anchor_solver = std::make_unique<host::SolverInstance>(*out.plugin_info, p);
      KeyframeAnchorOptions o;
      o.every_scans = c.runner.anchor_every_scans;
      o.rotation_gain = c.runner.anchor_rotation_gain;
      o.translation_gain = c.runner.anchor_translation_gain;
      o.max_translation_m = c.runner.keyframe_max_translation_m;
      o.max_rotation_deg = c.runner.keyframe_max_rotation_deg;
      anchor = KeyframeAnchor(o);
    }
  }

  NodeState& state(const std::string& name) { return nodes[index_of(name)]; }
  size_t index_of(const std::string& name) const {
    for (size_t i = 0; i < nodes.size(); ++i)
      if (nodes[i].config->name == name) return i;
    throw PluginError("internal: node '" + name + "' not found");
  }

  /// Sources of a node's only input port that produced this scan.
  std::vector<NodeState*> produced_inputs(const NodeState& s) {
    std::vector<NodeState*> out;
    for (const auto& [port, sources] : s.config->inputs)
      for (const std::string& src : sources)
        if (src != kSourceNodeName && state(src).produced) out.push_back(&state(src));
    return out;
  }

  void run_frontend(NodeState& s, NodeState& image_node, const lvo_motion_hint& hint, const LidarScan& prev,
                    const LidarScan& cur, StepResult& r) {
    const lvo_scan_view view_prev = make_scan_view(prev), view_cur = make_scan_view(cur);
    const lvo_frame_view frame_prev = image_node.frame_prev.view(&view_prev);
    const lvo_frame_view frame_cur = image_node.frame_cur.view(&view_cur);
    const auto t0 = Clock::now();
    lvo_correspondences_2d_out out{};
    s.frontend->match(frame_prev, frame_cur, &hint, out);
    const double call_ms = ms_since(t0);
    if (out.count > 0 && !out.data) throw PluginError(s.frontend->name() + " match: returned a count with null data");
    s.matches.assign(out.data, out.data + out.count);
    const double detect_ms = LVO_HAS_FIELD(&out, lvo_correspondences_2d_out, detect_ms) ? out.detect_ms : 0.0;
    r.times.detect_ms += detect_ms;
    r.times.match_ms += std::max(0.0, call_ms - detect_ms);
    r.num_features_prev += out.num_features_prev;
    r.num_features_cur += out.num_features_cur;
    r.num_matches += out.count;
    s.produced = true;
  }

  void run_lift(NodeState& s, const LidarScan& prev, const LidarScan& cur, StepResult& r) {
    const auto t0 = Clock::now();
    s.correspondences.clear();
    s.times_cur_s.clear();
    for (NodeState* in : produced_inputs(s)) {
      LiftStats stats;
      lift_correspondences(prev, cur, in->matches.data(), in->matches.size(), s.lift_options, s.lift_scratch, &stats,
                           &s.lift_source);
      s.correspondences.insert(s.correspondences.end(), s.lift_scratch.begin(), s.lift_scratch.end());
      if (r.deskewed)
        for (uint32_t i : s.lift_source) s.times_cur_s.push_back(firing_time_s(cur, in->matches[i].u_cur, in->matches[i].v_cur));
    }
    r.num_lifted += s.correspondences.size();
    s.produced = true;
    r.times.lift_ms += ms_since(t0);
  }

  void run_rejector(NodeState& s, const lvo_motion_hint& hint, StepResult& r) {
    const auto t0 = Clock::now();
    s.correspondences.clear();  // merged inputs: the indices below refer to this array
    s.times_cur_s.clear();
    for (NodeState* in : produced_inputs(s)) {
      s.correspondences.insert(s.correspondences.end(), in->correspondences.begin(), in->correspondences.end());
      s.times_cur_s.insert(s.times_cur_s.end(), in->times_cur_s.begin(), in->times_cur_s.end());
    }
    lvo_reject_input input{sizeof(lvo_reject_input), s.correspondences.data(), s.correspondences.size(), &hint};
    lvo_inliers_out out{};
    s.rejector->reject(input, out);
    r.times.reject_ms += ms_since(t0);
    if (out.count > 0 && !out.indices) throw PluginError(s.rejector->name() + " reject: returned a count with null indices");
    s.inliers.assign(out.indices, out.indices + out.count);
    for (uint32_t i : s.inliers)
      if (i >= s.correspondences.size()) throw PluginError(s.rejector->name() + " reject: inlier index out of range");
    s.has_model = out.has_model != 0;
    std::memcpy(s.T_model, out.T_prev_cur, sizeof(s.T_model));
    r.num_inliers = s.inliers.size();
    if (static_cast<int>(s.inliers.size()) < config.runner.min_inliers)
      throw StepFailure(s.rejector->name() + ": " + std::to_string(s.inliers.size()) + " inliers of " +
                        std::to_string(s.correspondences.size()) + " correspondences, runner.min_inliers is " +
                        std::to_string(config.runner.min_inliers));
    s.produced = true;
  }

  void run_solver(NodeState& s, NodeState& rejector, const lvo_motion_hint& hint, const LidarScan& prev,
                  const LidarScan& cur, StepResult& r) {
    const lvo_scan_view view_prev = make_scan_view(prev), view_cur = make_scan_view(cur);
    lvo_solve_input input{};
    input.struct_size = sizeof(lvo_solve_input);
    input.correspondences = rejector.correspondences.data();
    input.count = rejector.correspondences.size();
    input.indices = rejector.inliers.data();
    input.index_count = rejector.inliers.size();
    input.T_prev_cur_init = rejector.has_model ? rejector.T_model : nullptr;
    input.scan_prev = &view_prev;
    input.scan_cur = &view_cur;
    input.hint = &hint;
    if (r.deskewed && rejector.times_cur_s.size() == rejector.correspondences.size()) {
      input.time_cur_s = rejector.times_cur_s.data();
      set_deskew_velocities(input, velocity_ref_applied, velocity_cur_applied);
    }
    const auto t0 = Clock::now();
    s.solver->solve(input, s.pose);
    r.times.solve_ms += ms_since(t0);
    s.produced = true;
  }

  /// The output pose must be a finite rigid motion of plausible size.
  void accept_pose(const NodeState& s, StepResult& r) {
    const Eigen::Matrix4d T = sdk::to_matrix(s.pose.T_prev_cur);
    if (!T.allFinite()) throw StepFailure(s.solver->name() + ": returned a non-finite pose");
    const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0)
      throw StepFailure(s.solver->name() + ": returned a rotation that is not orthonormal");
    const double t_m = T.topRightCorner<3, 1>().norm(), angle_deg = rotation_angle_deg(R);
    if (t_m > config.runner.max_step_translation_m || angle_deg > config.runner.max_step_rotation_deg)
      throw StepFailure("implausible step: " + std::to_string(t_m) + " m, " + std::to_string(angle_deg) +
                        " deg (runner.max_step_translation_m / max_step_rotation_deg)");
    r.T_prev_cur = T;
    r.rmse_m = s.pose.rmse_m;
    r.condition = s.pose.condition;
    r.ok = true;
    sweep_correction.reset();
    deskew_response.reset();
    if (s.pose.has_deskew_response) {
      const DeskewResponse D = Eigen::Map<const Eigen::Matrix<double, 12, 18, Eigen::RowMajor>>(s.pose.deskew_response);
      if (D.allFinite()) deskew_response = D;
    }
    if (s.pose.has_sweep_velocity) {
      SweepVelocity c;
      for (int k = 0; k < 3; ++k) {
        c.angular_rad_per_s[k] = s.pose.sweep_velocity_correction[k];
        c.linear_m_per_s[k] = s.pose.sweep_velocity_correction[3 + k];
      }
      if (c.angular_rad_per_s.allFinite() && c.linear_m_per_s.allFinite()) sweep_correction = c;
    }
  }

  /// Projector nodes only (ProjectedScan's comment says why this half is separate). Frames are
  /// recycled through spare_frames, so their pixel buffers are not reallocated per scan.
  ProjectedScan project(std::shared_ptr<const LidarScan> scan) {
    const auto t0 = Clock::now();
    ProjectedScan out;
    out.data_ = std::make_unique<ProjectedScan::Data>();
    {
      const std::lock_guard<std::mutex> lock(spare_mutex);
      if (!spare_frames.empty()) {
        out.data_->frames = std::move(spare_frames.back());
        spare_frames.pop_back();
      }
    }
    out.data_->frames.resize(nodes.size());
    const lvo_scan_view view = make_scan_view(*scan);
    for (size_t i = 0; i < nodes.size(); ++i) {
      NodeState& s = nodes[i];
      if (!s.projector) continue;
      lvo_image_view image{}, mask{};
      s.projector->project(view, image, mask);
      out.data_->frames[i].assign(image, mask, next_frame_id++, scan->timestamp_ns(), s.config->name, scan->height,
                                  scan->width);
    }
    out.data_->project_ms = ms_since(t0);
    // Frontends that can (ABI 1.1 prepare) detect on the new image here, so a pipelined runner
    // overlaps detection of scan k+1 with matching of scan k. The result is identical either way.
    const auto t_prepare = Clock::now();
    for (NodeState& s : nodes) {
      if (!s.frontend || !s.frontend->has_prepare()) continue;
      const size_t image_node = index_of(s.config->inputs.at("image").front());
      if (!nodes[image_node].projector) continue;
      s.frontend->prepare(out.data_->frames[image_node].view(&view));
    }
    out.data_->prepare_ms = ms_since(t_prepare);
    out.data_->scan = std::move(scan);
    return out;
  }

  /// A scan buffer for a deskewed copy; reuses one that no step and no caller holds any more.
  std::shared_ptr<LidarScan> deskew_buffer() {
    for (const std::shared_ptr<LidarScan>& b : deskew_buffers)
      if (b.use_count() == 1) return b;
    deskew_buffers.push_back(std::make_shared<LidarScan>());
    return deskew_buffers.back();
  }

  /// `scan` undistorted for `velocity`, or `scan` itself when deskew is off or impossible (no
  /// timestamps, no motion estimate yet).
  std::shared_ptr<const LidarScan> deskewed(const std::shared_ptr<const LidarScan>& scan,
                                            const std::optional<SweepVelocity>& velocity, StepResult& r) {
    if (!config.runner.deskew || !velocity || !can_deskew(*scan)) return scan;
    const auto t0 = Clock::now();
    std::shared_ptr<LidarScan> out = deskew_buffer();
    deskew_scan(*scan, *velocity, *out);
    r.times.deskew_ms += ms_since(t0);
    r.deskewed = true;
    return out;
  }

  /// Keyframe policy: the scan just stepped becomes the next reference unless keyframes are on
  /// and it is still close to the current one with enough inliers (then matching against the
  /// same keyframe again does not add this step's error to the trajectory).
  bool becomes_reference(const StepResult& r, const Eigen::Matrix4d& T_ref_cur) const {
    const RunnerConfig& rc = config.runner;
    if (!rc.keyframes || !r.has_step || !r.ok) return true;
    return T_ref_cur.topRightCorner<3, 1>().norm() > rc.keyframe_max_translation_m ||
           rotation_angle_deg(T_ref_cur.topLeftCorner<3, 3>()) > rc.keyframe_max_rotation_deg ||
           static_cast<int>(r.num_inliers) < rc.keyframe_min_inliers;
  }

  /// Runs the graph's nodes on (ref, cur) and accepts the output pose into r. With
  /// `frontends` false the frontends' matches of this scan are reused (they do not depend on xyz).
  void run_nodes(const LidarScan& ref, const LidarScan& scan, const lvo_motion_hint& hint, StepResult& r, bool frontends) {
    for (NodeState& s : nodes) {
      try {
        switch (s.config->kind) {
          case NodeKind::Projector: break;
          case NodeKind::Frontend: {
            if (!frontends) break;
            NodeState& image_node = state(s.config->inputs.at("image").front());
            if (image_node.produced && image_node.frame_prev.valid()) run_frontend(s, image_node, hint, ref, scan, r);
            break;
          }
          case NodeKind::Lift:
            if (!produced_inputs(s).empty()) run_lift(s, ref, scan, r);
            break;
          case NodeKind::Rejector:
            if (!produced_inputs(s).empty()) run_rejector(s, hint, r);
            break;
          case NodeKind::Solver: {
            NodeState& rej = state(s.config->inputs.at("inliers").front());
            if (rej.produced) run_solver(s, rej, hint, ref, scan, r);
            break;
          }
        }
      } catch (const StepFailure& e) {
        if (r.failure.empty()) r.failure = e.what();
      }
    }
    NodeState& out = state(config.output_node);
    try {
      if (out.produced) accept_pose(out, r);
    } catch (const StepFailure& e) {
      r.failure = e.what();
    }
  }

  /// Second pass of a step: both scans deskewed again with the motion the first pass solved,
  /// the step solved again with the frontends' matches kept.
  /// - The reference's sweep spans the step, so its mean velocity is the step over dt. Always done
  ///   when the reference had no estimate of its own (the first scan, or the one after a failed
  ///   step): its xyz still have all of its sweep's distortion, which a hand-held sensor's pitch
  ///   makes a degree.
  /// - With runner.deskew_two_pass, every step: the change of the velocity within the reference's
  ///   sweep from the sweeps before and after it (central difference of their means; the one
  ///   after is this scan's, estimated by the first pass), and within this scan's from its
  ///   reference's to its own (one-sided); each difference is taken after rotating the
  ///   neighbour's velocity into the sweep's own frame.
  /// Returns the scan now current (the first pass's if the second fails).
  std::shared_ptr<const LidarScan> solve_again_deskewed(bool consecutive, double dt_s,
                                                        const std::shared_ptr<const LidarScan>& raw,
                                                        std::shared_ptr<const LidarScan> cur, const lvo_motion_hint& hint,
                                                        StepResult& r) {
    const RunnerConfig& rc = config.runner;
    if (!r.ok || !consecutive || !rc.deskew || !scan_ref_raw || !(dt_s > 0.0)) return cur;
    if (!rc.deskew_two_pass && velocity_ref_estimated) return cur;
    if (!can_deskew(*scan_ref_raw) || !can_deskew(*raw)) return cur;
    SweepVelocity v_ref = velocity_of_step(r.T_prev_cur, dt_s);  // T_ref_cur: the reference is the last scan
    SweepVelocity v_cur = v_ref;  // constant velocity, unless the first pass estimated this sweep's
    if (r.deskewed && sweep_correction) {
      v_cur = velocity_cur_applied;
      v_cur.angular_rad_per_s += sweep_correction->angular_rad_per_s + v_ref.angular_rad_per_s -
                                 velocity_ref_applied.angular_rad_per_s;
      v_cur.linear_m_per_s += sweep_correction->linear_m_per_s + v_ref.linear_m_per_s - velocity_ref_applied.linear_m_per_s;
    }
    if (rc.deskew_two_pass) {
      // Velocities compared in one frame: the reference's for its sweep, this scan's for its own.
      const Eigen::Matrix3d R_ref_cur = r.T_prev_cur.topLeftCorner<3, 3>();
      if (velocity_before_ref)
        set_velocity_change(v_ref, R_ref_cur, v_cur, R_before_ref.transpose(), *velocity_before_ref, 2.0 * dt_s);
      const SweepVelocity own = v_cur;
      set_velocity_change(v_cur, Eigen::Matrix3d::Identity(), own, R_ref_cur.transpose(), v_ref, dt_s);
    }
    StepResult redo = r;
    const std::shared_ptr<const LidarScan> ref = deskewed(scan_ref_raw, v_ref, redo);
    const std::shared_ptr<const LidarScan> cur_redo = deskewed(raw, v_cur, redo);
    redo.deskewed = true;
    redo.ok = false;
    redo.failure.clear();
    redo.num_lifted = 0;
    for (NodeState& s : nodes)
      if (!s.projector && !s.frontend) s.produced = false;
    const SweepVelocity keep_ref = velocity_ref_applied, keep_cur = velocity_cur_applied;
    const std::optional<SweepVelocity> keep_correction = sweep_correction;
    const std::optional<DeskewResponse> keep_response = deskew_response;
    velocity_ref_applied = v_ref;
    velocity_cur_applied = v_cur;
    run_nodes(*ref, *cur_redo, hint, redo, false);
    if (!redo.ok) {  // keep the first pass's solution
      velocity_ref_applied = keep_ref;
      velocity_cur_applied = keep_cur;
      sweep_correction = keep_correction;
      deskew_response = keep_response;
      r.times = redo.times;
      return cur;
    }
    r = redo;
    scan_ref = ref;
    return cur_redo;
  }

  /// Fills `k` (reusing its buffers) with the frontends' matches of this step and what smoothing
  /// needs to solve it again later (velocity_before is set by the caller, once this step's
  /// smoothing of the last one is done).
  void keep_step(const std::shared_ptr<const LidarScan>& cur_raw, const StepResult& r, double dt_s,
                 const lvo_motion_hint& hint, KeptStep& k) const {
    k.ref_raw = scan_ref_raw;
    k.cur_raw = cur_raw;
    k.T_ref_cur = r.T_prev_cur;
    k.dt_s = dt_s;
    k.hint = hint;
    k.ref_applied = velocity_ref_applied;
    k.cur_applied = velocity_cur_applied;
    k.cur_correction = sweep_correction;
    k.deskew_response = deskew_response;
    k.velocity_before.reset();
    k.R_before_ref.setIdentity();
    k.matches.resize(nodes.size());
    k.matched.assign(nodes.size(), 0);
    for (size_t i = 0; i < nodes.size(); ++i) {
      if (!nodes[i].frontend) continue;
      k.matches[i] = nodes[i].matches;  // copy-assignment keeps k's capacity
      k.matched[i] = nodes[i].produced ? 1 : 0;
    }
  }

  /// Fixed-lag smoothing: the kept step (scan k-1 -> k) solved again now that this step (k -> k+1)
  /// and this scan's sweep velocity are known. Each of the two sweeps is deskewed with its mean
  /// velocity as first estimated (the velocity it was deskewed with as a reference: the solver's
  /// continuous-time fit to that sweep's own points, anchored by the step; on the simulated walk,
  /// loop and corridor it beats the step's end points as the mean, 3.4 against 5.0 mm per step on
  /// the walk) and the change within the sweep that the sweeps on either side imply (central
  /// difference of the steps' mean velocities, each rotated into the sweep's own frame; one-sided
  /// for the first). The causal deskew only had the previous sweep's velocity and the solver's
  /// estimate of the current one, so a turn ending mid-sweep went into the step. With
  /// runner.smoothing_solve_again false and a solver that reports its deskew response, the step is
  /// moved by that instead of solved again (move_by_deskew_response).
  /// Sets r.T_prev_cur_previous_smoothed when the correction succeeds and is plausible.
  void smooth_previous_step(double dt_s, StepResult& r) {
    if (!kept_step || kept_step->cur_raw != scan_ref_raw || !(kept_step->dt_s > 0.0) || !(dt_s > 0.0)) return;
    const KeptStep& k = *kept_step;
    if (!can_deskew(*k.ref_raw) || !can_deskew(*k.cur_raw)) return;
    const Eigen::Matrix3d R_a = k.T_ref_cur.topLeftCorner<3, 3>();  // p_{k-1} = R_a p_k
    const Eigen::Matrix3d R_b = r.T_prev_cur.topLeftCorner<3, 3>();  // p_k = R_b p_{k+1}
    const SweepVelocity step_a = velocity_of_step(k.T_ref_cur, k.dt_s);  // over sweep k-1, frame k-1
    const SweepVelocity step_b = velocity_of_step(r.T_prev_cur, dt_s);   // over sweep k, frame k
    const SweepVelocity next = velocity_last.value_or(step_b);          // sweep k+1's estimate, frame k+1
    // A reference never deskewed with an estimate (all zero) has only the step's mean.
    SweepVelocity v_a = is_zero(k.ref_applied) ? step_a : k.ref_applied;
    SweepVelocity v_b = is_zero(velocity_ref_applied) ? step_b : velocity_ref_applied;
    const double dt_mean_s = 0.5 * (k.dt_s + dt_s);
    if (k.velocity_before)  // R_before_ref^T: sweep k-2's frame -> k-1's
      set_velocity_change(v_a, R_a, step_b, k.R_before_ref.transpose(), *k.velocity_before, 2.0 * dt_mean_s);
    else
      set_velocity_change(v_a, R_a, step_b, Eigen::Matrix3d::Identity(), step_a, dt_mean_s);
    set_velocity_change(v_b, R_b, next, R_a.transpose(), step_a, 2.0 * dt_mean_s);

    // (The response has no column for the reference's mean: a reference never deskewed with an
    // estimate, whose mean the step's replaces above, is solved again.)
    if (!config.runner.smoothing_solve_again && k.deskew_response && k.cur_correction && !is_zero(k.ref_applied)) {
      move_by_deskew_response(k, v_a, v_b, r);
      return;
    }
    StepResult again;
    again.has_step = true;
    const std::shared_ptr<const LidarScan> ref = deskewed(k.ref_raw, v_a, again);
    const std::shared_ptr<const LidarScan> cur = deskewed(k.cur_raw, v_b, again);
    again.deskewed = true;
    for (size_t i = 0; i < nodes.size(); ++i) {
      NodeState& s = nodes[i];
      if (s.frontend) {
        std::swap(s.matches, kept_step->matches[i]);
        s.produced = kept_step->matched[i] != 0;
      } else if (!s.projector) {
        s.produced = false;
      }
    }
    const SweepVelocity keep_ref = velocity_ref_applied, keep_cur = velocity_cur_applied;
    const std::optional<SweepVelocity> keep_correction = sweep_correction;
    const std::optional<DeskewResponse> keep_response = deskew_response;
    velocity_ref_applied = v_a;
    velocity_cur_applied = v_b;
    run_nodes(*ref, *cur, k.hint, again, false);
    const SweepVelocity cur_motion = with_correction(v_b, sweep_correction);
    velocity_ref_applied = keep_ref;
    velocity_cur_applied = keep_cur;
    sweep_correction = keep_correction;
    deskew_response = keep_response;
    for (size_t i = 0; i < nodes.size(); ++i)
      if (nodes[i].frontend) std::swap(nodes[i].matches, kept_step->matches[i]);
    r.times.deskew_ms += again.times.deskew_ms;
    r.times.lift_ms += again.times.lift_ms;
    r.times.reject_ms += again.times.reject_ms;
    r.times.solve_ms += again.times.solve_ms;
    if (!again.ok) return;
    // Trust check: the sweeps' motion moves a step by tenths of a degree and millimetres; a
    // second solve far from the first locked onto something else (keep the first).
    const Eigen::Matrix4d dT = k.T_ref_cur.inverse() * again.T_prev_cur;
    if (dT.topRightCorner<3, 1>().norm() > kMaxSmoothingCorrectionM ||
        rotation_angle_deg(dT.topLeftCorner<3, 3>()) > kMaxSmoothingCorrectionDeg)
      return;
    r.T_prev_cur_previous_smoothed = again.T_prev_cur;
    const double fraction = config.runner.pose_time_fraction;
    r.T_prev_cur_at_pose_time_previous_smoothed = step_at_pose_times(
        T_scan_pose(*k.ref_raw, v_a, fraction), again.T_prev_cur, T_scan_pose(*k.cur_raw, cur_motion, fraction));
  }

  /// runner.smoothing_solve_again false: the kept step moved by the solver's first-order response
  /// (lvo_pose_out.deskew_response) to what smoothing found for its two sweeps: the changes within
  /// them (v_a, v_b) and the current sweep's velocity as the next step re-anchored it (v_b's mean;
  /// the centre of the solver's sweep prior). A 12 x 18 product instead of a second deskew and
  /// solve; the reference's mean stays the one the step was solved with.
  void move_by_deskew_response(const KeptStep& k, const SweepVelocity& v_a, const SweepVelocity& v_b, StepResult& r) const {
    Eigen::Matrix<double, 18, 1> bend;  // what the step was solved without
    bend << v_a.angular_change_rad_per_s2 - k.ref_applied.angular_change_rad_per_s2,
        v_a.linear_change_m_per_s2 - k.ref_applied.linear_change_m_per_s2,
        v_b.angular_change_rad_per_s2 - k.cur_applied.angular_change_rad_per_s2,
        v_b.linear_change_m_per_s2 - k.cur_applied.linear_change_m_per_s2,
        v_b.angular_rad_per_s - k.cur_applied.angular_rad_per_s, v_b.linear_m_per_s - k.cur_applied.linear_m_per_s;
    const Eigen::Matrix<double, 12, 1> dx = *k.deskew_response * bend;
    if (!dx.allFinite() || dx.segment<3>(3).norm() > kMaxSmoothingCorrectionM ||
        dx.head<3>().norm() * 180.0 / M_PI > kMaxSmoothingCorrectionDeg)
      return;
    Eigen::Matrix4d T = k.T_ref_cur;  // T <- Exp(dx) T, as the solver steps
    const Eigen::Matrix3d dR = rotation_of(dx.head<3>());
    T.topLeftCorner<3, 3>() = dR * k.T_ref_cur.topLeftCorner<3, 3>();
    T.topRightCorner<3, 1>() = dR * k.T_ref_cur.topRightCorner<3, 1>() + dx.segment<3>(3);
    SweepVelocity ref_motion = k.ref_applied;
    ref_motion.angular_change_rad_per_s2 = v_a.angular_change_rad_per_s2;
    ref_motion.linear_change_m_per_s2 = v_a.linear_change_m_per_s2;
    SweepVelocity cur_motion = with_correction(k.cur_applied, k.cur_correction);
    cur_motion.angular_rad_per_s += dx.segment<3>(6);
    cur_motion.linear_m_per_s += dx.segment<3>(9);
    cur_motion.angular_change_rad_per_s2 = v_b.angular_change_rad_per_s2;
    cur_motion.linear_change_m_per_s2 = v_b.linear_change_m_per_s2;
    const double fraction = config.runner.pose_time_fraction;
    r.T_prev_cur_previous_smoothed = T;
    r.T_prev_cur_at_pose_time_previous_smoothed =
        step_at_pose_times(T_scan_pose(*k.ref_raw, ref_motion, fraction), T, T_scan_pose(*k.cur_raw, cur_motion, fraction));
  }

  /// runner.keyframe_anchoring, once the step is solved and scan_last is this scan as it will be
  /// referenced. Without smoothing this scan's step is final: it gets its share of the pending
  /// correction now. With fixed_lag_smoothing the LAST scan's step is final now (revised or not):
  /// that one is anchored and handed back corrected as the revision, and this scan waits.
  void anchor_step(StepResult& r) {
    AnchorScan now{scan_last,  velocity_last_applied, velocity_last_estimated, r.has_step,
                   r.ok,       r.deskewed,            r.T_prev_cur_at_pose_time};
    if (!config.runner.fixed_lag_smoothing) {
      anchor_scan_step(now, r);
      r.T_prev_cur_at_pose_time = now.step;
      return;
    }
    if (anchor_lagged) {
      AnchorScan& last = *anchor_lagged;
      if (r.T_prev_cur_at_pose_time_previous_smoothed) last.step = *r.T_prev_cur_at_pose_time_previous_smoothed;
      anchor_scan_step(last, r);
      if (last.has_step && last.ok) r.T_prev_cur_at_pose_time_previous_smoothed = last.step;
    }
    anchor_lagged = std::move(now);
  }

  /// One scan through the anchor: its output step corrected, the registration when due, and
  /// the scan as the next anchor when it is far enough from this one.
  void anchor_scan_step(AnchorScan& a, StepResult& r) {
    if (a.has_step && a.ok && anchor.has_anchor()) {
      a.step = anchor.correct_step(a.step);
      if (anchor.registration_due()) register_against_anchor(a, r);
      if (!anchor.wants_new_anchor()) return;
    } else if (a.has_step && !a.ok) {
      anchor.reset();  // a fallback step is a prediction: the chain to the anchor is broken
    }
    // Only a scan undistorted with its own sweep velocity (or one that cannot be deskewed: no
    // column timestamps) is an anchor: the first scan still carries the motion of its sweep (up
    // to a degree on the hand-held walk), and every registration against it would too.
    if (config.runner.deskew && can_deskew(*a.scan) && !a.estimated) {
      anchor.reset();
      return;
    }
    anchor_ref = a;
    anchor.set_anchor();
  }

  void register_against_anchor(const AnchorScan& a, StepResult& r) {
    const auto t0 = Clock::now();
    const lvo_scan_view view_anchor = make_scan_view(*anchor_ref.scan), view_cur = make_scan_view(*a.scan);
    lvo_motion_hint hint{};
    hint.struct_size = sizeof(lvo_motion_hint);
    hint.has_prediction = 1;
    // The anchor chains poses at the scans' pose times; the solver registers the scans as
    // deskewed to their scan times.
    const double fraction = config.runner.pose_time_fraction;
    const Eigen::Matrix4d T_scan_pose_anchor = T_scan_pose(*anchor_ref.scan, anchor_ref.applied, fraction);
    const Eigen::Matrix4d T_scan_pose_cur = T_scan_pose(*a.scan, a.applied, fraction);
    sdk::to_array(T_scan_pose_anchor * anchor.T_anchor_cur() * T_scan_pose_cur.inverse(), hint.T_prev_cur);
    lvo_solve_input input{};
    input.struct_size = sizeof(lvo_solve_input);
    input.scan_prev = &view_anchor;
    input.scan_cur = &view_cur;
    input.hint = &hint;
    // No correspondences, but the deskew velocities: a dense solver finds the pixel each point of
    // the deskewed anchor was measured in through them (the solver is rigid: continuous_time false).
    static const double kNoFiringTimes[1] = {0.0};
    if (a.deskewed) {
      input.time_cur_s = kNoFiringTimes;
      set_deskew_velocities(input, anchor_ref.applied, a.applied);
    }
    lvo_pose_out pose{};
    pose.struct_size = sizeof(lvo_pose_out);
    try {
      anchor_solver->solve(input, pose);
      const Eigen::Matrix4d T = step_at_pose_times(T_scan_pose_anchor, sdk::to_matrix(pose.T_prev_cur), T_scan_pose_cur);
      const Eigen::Matrix4d D = anchor.T_anchor_cur().inverse() * T;
      spdlog::debug("keyframe anchoring: scan {} against {}: {:.4f} m, {:.4f} deg from the chain ({} dense residuals)",
                    a.scan->scan_index, anchor_ref.scan->scan_index, D.topRightCorner<3, 1>().norm(),
                    rotation_angle_deg(D.topLeftCorner<3, 3>()), pose.num_used);
      if (!anchor.add_registration(T))
        spdlog::debug("keyframe anchoring: the registration against scan {} is too far from the chain; not used",
                      anchor_ref.scan->scan_index);
    } catch (const StepFailure& e) {
      spdlog::debug("keyframe anchoring: no registration against scan {}: {}", anchor_ref.scan->scan_index, e.what());
    }
    r.times.solve_ms += ms_since(t0);
  }

  StepResult step(ProjectedScan projected, const std::optional<Eigen::Matrix4d>& prediction) {
    const auto t_start = Clock::now();
    ProjectedScan::Data& in = *projected.data_;
    StepResult r;
    r.times.project_ms = in.project_ms;
    r.times.detect_ms = in.prepare_ms;

    // The last scan becomes the reference, or the keyframe stays.
    const bool consecutive = last_becomes_reference && scan_last;  // the reference is the previous scan
    if (consecutive) {
      scan_ref = scan_last;
      scan_ref_raw = scan_last_raw;
      velocity_ref_applied = velocity_last_applied;
      velocity_ref_estimated = velocity_last_estimated;
      velocity_before_ref = velocity_ref_anchor;  // the previous step's motion: the sweep before this reference's
      R_before_ref = R_ref_anchor;
      velocity_ref_anchor.reset();
      T_ref_last = T_ref_last_at_pose_time = Eigen::Matrix4d::Identity();
    }
    r.has_step = scan_ref != nullptr;
    r.keyframe_index = scan_ref ? scan_ref->scan_index : in.scan->scan_index;
    const double dt_s = scan_last ? static_cast<double>(in.scan->timestamp_ns() - scan_last->timestamp_ns()) * 1e-9 : 0.0;
    // The sweep velocity of the last scan is the best guess for this one's (the motion during the
    // sweep is what distorts it); before any estimate, the constant-velocity prediction.
    std::optional<SweepVelocity> velocity_guess = velocity_last;
    if (!velocity_guess && prediction && dt_s > 0.0) velocity_guess = velocity_of_step(*prediction, dt_s);
    std::shared_ptr<const LidarScan> cur = deskewed(in.scan, velocity_guess, r);
    velocity_cur_applied = r.deskewed ? *velocity_guess : SweepVelocity{};
    sweep_correction.reset();
    deskew_response.reset();

    // Stages see the motion from the reference to this scan.
    lvo_motion_hint hint{};
    hint.struct_size = sizeof(lvo_motion_hint);
    hint.has_prediction = prediction.has_value();
    sdk::to_array(T_ref_last * prediction.value_or(Eigen::Matrix4d::Identity()), hint.T_prev_cur);

    for (NodeState& s : nodes) s.produced = false;
    // Install this scan's images: it becomes cur; the old cur becomes prev if it is the new
    // reference, and the frame that falls out goes back to project() for reuse.
    for (size_t i = 0; i < nodes.size(); ++i) {
      NodeState& s = nodes[i];
      if (!s.projector) continue;
      if (last_becomes_reference) std::swap(s.frame_prev, s.frame_cur);
      std::swap(s.frame_cur, in.frames[i]);
      s.produced = true;
    }
    {
      const std::lock_guard<std::mutex> lock(spare_mutex);
      if (spare_frames.size() < 4) spare_frames.push_back(std::move(in.frames));
    }

    Eigen::Matrix4d T_ref_cur = Eigen::Matrix4d::Identity(), T_ref_cur_at_pose_time = Eigen::Matrix4d::Identity();
    if (r.has_step) {
      run_nodes(*scan_ref, *cur, hint, r, true);
      cur = solve_again_deskewed(consecutive, dt_s, in.scan, cur, hint, r);
      if (!r.ok && r.failure.empty()) r.failure = "the output node '" + config.output_node + "' produced no pose";
      if (r.ok) {
        T_ref_cur = r.T_prev_cur;
        r.T_prev_cur = T_ref_last.inverse() * T_ref_cur;  // callers chain scan-to-scan steps
        const double fraction = config.runner.pose_time_fraction;
        r.T_scan_pose = T_scan_pose(*in.scan, with_correction(velocity_cur_applied, sweep_correction), fraction);
        T_ref_cur_at_pose_time =
            step_at_pose_times(T_scan_pose(*scan_ref, velocity_ref_applied, fraction), T_ref_cur, r.T_scan_pose);
        r.T_prev_cur_at_pose_time = T_ref_last_at_pose_time.inverse() * T_ref_cur_at_pose_time;
      }
    }

    last_becomes_reference = becomes_reference(r, T_ref_cur);
    // This scan's sweep velocity: the solver's continuous-time estimate (anchored), else the step's motion.
    if (r.ok && consecutive && dt_s > 0.0) {
      velocity_ref_anchor = velocity_of_step(r.T_prev_cur, dt_s);
      R_ref_anchor = r.T_prev_cur.topLeftCorner<3, 3>();
    }
    velocity_last.reset();
    if (r.ok && sweep_correction) {
      // guess + correction; against the previous scan, the reference's level is re-anchored too.
      // (Against an older keyframe it is not: the solver's prior holds the correction near the
      // guess, so adding the keyframe's anchor offset every step would accumulate it.)
      SweepVelocity v = with_correction(velocity_cur_applied, sweep_correction);
      if (consecutive && velocity_ref_anchor) {
        v.angular_rad_per_s += velocity_ref_anchor->angular_rad_per_s - velocity_ref_applied.angular_rad_per_s;
        v.linear_m_per_s += velocity_ref_anchor->linear_m_per_s - velocity_ref_applied.linear_m_per_s;
      }
      velocity_last = v;
    } else if (r.ok && dt_s > 0.0) {
      velocity_last = velocity_of_step(r.T_prev_cur, dt_s);
    } else if (r.deskewed) {
      velocity_last = velocity_cur_applied;
    }
    if (config.runner.fixed_lag_smoothing) {
      if (r.ok && consecutive && dt_s > 0.0 && scan_ref_raw) {
        KeptStep& kept = spare_step;
        keep_step(in.scan, r, dt_s, hint, kept);
        smooth_previous_step(dt_s, r);
        if (kept_step && kept_step->cur_raw == scan_ref_raw) {
          // The sweep before the new kept step's reference is the old kept step's: its mean
          // velocity from that step, as smoothed if it was.
          const Eigen::Matrix4d T = r.T_prev_cur_previous_smoothed.value_or(kept_step->T_ref_cur);
          kept.velocity_before = velocity_of_step(T, kept_step->dt_s);
          kept.R_before_ref = T.topLeftCorner<3, 3>();
        }
        if (!kept_step) kept_step.emplace();
        std::swap(*kept_step, kept);
        kept.ref_raw.reset();  // the old step's buffers stay for the next scan, its scans go
        kept.cur_raw.reset();
      } else {
        kept_step.reset();
      }
    }
    scan_last = cur;
    scan_last_raw = in.scan;
    velocity_last_applied = velocity_cur_applied;
    velocity_last_estimated = false;
    if (last_becomes_reference && r.ok && r.deskewed) {
      scan_last = deskewed(in.scan, velocity_last, r);  // the estimate beats the guess it was deskewed with
      velocity_last_applied = *velocity_last;
      velocity_last_estimated = true;
    }
    T_ref_last = T_ref_cur;
    T_ref_last_at_pose_time = T_ref_cur_at_pose_time;
    r.new_keyframe = last_becomes_reference;
    if (anchor_solver) anchor_step(r);
    in.scan.reset();
    // Projection ran earlier (maybe on another thread): its time is added, not the gap between.
    r.times.total_ms = in.project_ms + in.prepare_ms + ms_since(t_start);
    return r;
  }
};

ProjectedScan::ProjectedScan() = default;
ProjectedScan::~ProjectedScan() = default;
ProjectedScan::ProjectedScan(ProjectedScan&&) noexcept = default;
ProjectedScan& ProjectedScan::operator=(ProjectedScan&&) noexcept = default;
const LidarScan& ProjectedScan::scan() const { return *data_->scan; }
double ProjectedScan::project_ms() const { return data_->project_ms; }

Pipeline::Pipeline(const PipelineConfig& config) : impl_(std::make_unique<Impl>(config)) {}
Pipeline::~Pipeline() = default;

StepResult Pipeline::process(LidarScan scan, const std::optional<Eigen::Matrix4d>& T_prev_cur_predicted) {
  return process(std::make_shared<const LidarScan>(std::move(scan)), T_prev_cur_predicted);
}

StepResult Pipeline::process(std::shared_ptr<const LidarScan> scan,
                             const std::optional<Eigen::Matrix4d>& T_prev_cur_predicted) {
  return step(project(std::move(scan)), T_prev_cur_predicted);
}

ProjectedScan Pipeline::project(std::shared_ptr<const LidarScan> scan) {
  if (!scan) throw PluginError("internal: Pipeline::project on a null scan");
  return impl_->project(std::move(scan));
}

StepResult Pipeline::step(ProjectedScan projected, const std::optional<Eigen::Matrix4d>& T_prev_cur_predicted) {
  if (!projected.data_ || !projected.data_->scan) throw PluginError("internal: Pipeline::step on an empty ProjectedScan");
  return impl_->step(std::move(projected), T_prev_cur_predicted);
}

const LidarScan* Pipeline::last_scan() const { return impl_->scan_last.get(); }

void Pipeline::reset() {
  impl_->scan_ref.reset();
  impl_->scan_last.reset();
  impl_->scan_last_raw.reset();
  impl_->scan_ref_raw.reset();
  impl_->velocity_last_estimated = impl_->velocity_ref_estimated = false;
  impl_->velocity_before_ref.reset();
  impl_->R_before_ref = impl_->R_ref_anchor = Eigen::Matrix3d::Identity();
  impl_->T_ref_last = impl_->T_ref_last_at_pose_time = Eigen::Matrix4d::Identity();
  impl_->last_becomes_reference = true;
  impl_->velocity_last.reset();
  impl_->velocity_last_applied = impl_->velocity_ref_applied = SweepVelocity{};
  impl_->velocity_ref_anchor.reset();
  impl_->kept_step.reset();
  impl_->anchor.reset();
  impl_->anchor_ref = Impl::AnchorScan{};
  impl_->anchor_lagged.reset();
  impl_->spare_step = Impl::KeptStep{};
  for (NodeState& s : impl_->nodes) {
    s.frame_prev.invalidate();  // keeps the pixel buffers for the next sequence
    s.frame_cur.invalidate();
    for (host::PluginInstance* p : {static_cast<host::PluginInstance*>(s.projector.get()),
                                    static_cast<host::PluginInstance*>(s.frontend.get()),
                                    static_cast<host::PluginInstance*>(s.rejector.get()),
                                    static_cast<host::PluginInstance*>(s.solver.get())})
      if (p) p->reset();
  }
  if (impl_->anchor_solver) impl_->anchor_solver->reset();
}

}  // namespace lvo
