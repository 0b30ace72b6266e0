#include "graph/node_ports.hpp"

#include <limits>

#include "lvo/pose_time.hpp"

namespace lvo::graph {

const std::vector<KindSpec>& kind_specs() {
  static const std::vector<KindSpec> specs = {
      {NodeKind::Projector, "projector", true, {{"scan", PortType::Scan, false, kSourceNodeName}}, {"image", PortType::Image, false, ""}},
      {NodeKind::Frontend, "frontend", true, {{"image", PortType::Image, false, ""}}, {"matches", PortType::Matches2D, false, ""}},
      {NodeKind::Lift, "lift", false, {{"matches", PortType::Matches2D, true, ""}}, {"correspondences", PortType::Correspondences3D, false, ""}},
      {NodeKind::Rejector, "rejector", true, {{"correspondences", PortType::Correspondences3D, true, ""}}, {"inliers", PortType::Inliers, false, ""}},
      {NodeKind::Solver, "solver", true, {{"inliers", PortType::Inliers, false, ""}}, {"pose", PortType::Pose, false, ""}},
  };
  return specs;
}

const KindSpec* find_kind(const std::string& word) {
  for (const KindSpec& k : kind_specs())
    if (word == k.word) return &k;
  return nullptr;
}

const KindSpec& spec_of(NodeKind kind) {
  for (const KindSpec& k : kind_specs())
    if (k.kind == kind) return k;
  return kind_specs().front();
}

}  // namespace lvo::graph

namespace lvo {

const char* node_kind_name(NodeKind kind) { return graph::spec_of(kind).word; }

const char* port_type_name(PortType type) {
  switch (type) {
    case PortType::Scan: return "scan";
    case PortType::Image: return "image";
    case PortType::Matches2D: return "2D matches";
    case PortType::Correspondences3D: return "3D correspondences";
    case PortType::Inliers: return "inliers";
    default: return "pose";
  }
}

namespace {
host::ParamInfo number(const char* name, double def, double lo, double hi, const char* unit, const char* doc) {
  host::ParamInfo p;
  p.name = name;
  p.type = LVO_PARAM_DOUBLE;
  p.default_number = def;
  p.min_value = lo;
  p.max_value = hi;
  p.unit = unit;
  p.doc = doc;
  return p;
}
host::ParamInfo integer(const char* name, int def, int lo, int hi, const char* doc) {
  host::ParamInfo p = number(name, def, lo, hi, "", doc);
  p.type = LVO_PARAM_INT;
  return p;
}
host::ParamInfo boolean(const char* name, bool def, const char* doc) {
  host::ParamInfo p = number(name, def ? 1 : 0, 0, 1, "", doc);
  p.type = LVO_PARAM_BOOL;
  return p;
}
}  // namespace

const std::vector<host::ParamInfo>& lift_node_params() {
  static const std::vector<host::ParamInfo> params = {
      number("min_range_m", 0.5, 0.0, 1000.0, "m", "Returns closer than this are not lifted (sensor housing, operator)."),
      number("max_range_m", 200.0, 0.0, 10000.0, "m", "Returns farther than this are not lifted (few cm per pixel beyond)."),
      number("max_depth_jump_fraction", 0.1, 0.0, 1.0, "",
             "Neighbouring ranges differing by more than this fraction of the nearer one are a depth edge (mixed pixels)."),
      boolean("subpixel", true, "Interpolate xyz bilinearly at the sub-pixel position where the neighbourhood is continuous."),
      number("weight_reference_range_m", 20.0, 0.0, 1e4, "m",
             "Range at which a point's angular noise equals its range noise; sets correspondence weights (0: all 1)."),
  };
  return params;
}

const std::vector<host::ParamInfo>& runner_params() {
  static const std::vector<host::ParamInfo> params = {
      integer("min_inliers", 8, 3, 100000, "A step with fewer inliers falls back to the constant-velocity prediction."),
      number("max_step_translation_m", 10.0, 0.0, 1e6, "m", "A step moving farther than this is rejected as a failure."),
      number("max_step_rotation_deg", 90.0, 0.0, 180.0, "deg", "A step rotating more than this is rejected as a failure."),
      boolean("deskew", false,
              "Undistort each scan's xyz for the motion during its sweep (per-column timestamps, constant velocity); "
              "skipped for inputs without timestamps."),
      boolean("deskew_two_pass", false,
              "With deskew: once the step is solved, deskew both scans again with the motion it implies (the reference's "
              "sweep spans the step; the velocity changing within the sweep from the neighbouring sweeps') and solve the "
              "step again: a hand-held sensor's velocity changes within one sweep. One more lift/reject/solve per scan."),
      boolean("fixed_lag_smoothing", false,
              "With deskew: once the next scan is in, correct each step for the motion on either side of its two "
              "sweeps (the mean over the sweep from the steps, its change from the neighbouring sweeps'), so a turn "
              "or a pitch that changes within a sweep is not taken as motion. The trajectory is written one scan late; "
              "smoothing_solve_again says how (a second lift/reject/solve per scan, or the solver's deskew response)."),
      boolean("smoothing_solve_again", true,
              "With fixed_lag_smoothing: solve the step again (true), or, when the solver reports how its solution "
              "responds to a bent deskew (lvo_pose_out.deskew_response, p2plane), move it by that first-order response "
              "instead: no second solve."),
      boolean("keyframes", false,
              "Match each scan against the last keyframe instead of the previous scan: no drift while standing still or creeping."),
      number("keyframe_max_translation_m", 1.0, 0.0, 1e3, "m", "With keyframes: a new keyframe once a scan is farther than this from the last."),
      number("keyframe_max_rotation_deg", 10.0, 0.0, 180.0, "deg", "With keyframes: a new keyframe once a scan has rotated more than this from the last."),
      integer("keyframe_min_inliers", 100, 3, 100000,
              "With keyframes: a new keyframe after a step with fewer inliers than this (the overlap is shrinking)."),
      boolean("keyframe_anchoring", false,
              "Keep the scan-to-scan steps as the trajectory, but every anchor_every_scans scans also register the scan "
              "against a keyframe (the anchor; a new one after keyframe_max_translation_m / keyframe_max_rotation_deg) "
              "with the dense pose solver, and spread a fraction of the difference over the next steps: the per-step "
              "error of scan-to-scan matching with the drift of a keyframe chain. Needs a pose solver with seed: hint "
              "(p2plane); not with keyframes."),
      integer("anchor_every_scans", 4, 1, 1000, "With keyframe_anchoring: scans between registrations against the anchor."),
      number("anchor_rotation_gain", 0.35, 0.0, 1.0, "",
             "With keyframe_anchoring: fraction of the rotation between the chained pose and the registration removed per "
             "registration (0: none, 1: all of it), spread over the next anchor_every_scans steps."),
      number("anchor_translation_gain", 0.1, 0.0, 1.0, "",
             "With keyframe_anchoring: the same for the translation (a registration over a metre holds rotation better "
             "than the chain does, translation less so)."),
      number("pose_time_fraction", kPoseTimeSweepFraction, 0.0, 1.0, "",
             "When in its sweep each scan's pose is reported (trajectory.tum), as a fraction of the sweep after column "
             "0: 0.2113, the first Gauss-Legendre node, is where a continuous-time fit is not biased by the motion "
             "changing within the sweep; 0 gives the poses at the scan times (column 0), e.g. for a ground truth "
             "stamped there."),
  };
  return params;
}

}  // namespace lvo
