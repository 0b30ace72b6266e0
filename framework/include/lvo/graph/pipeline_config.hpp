#pragma once
// The YAML pipeline graph (ARCHITECTURE.md "The pipeline YAML"): named nodes, each a plugin of a
// kind (or the built-in `lift`), with params and inputs bound to other nodes' output ports.
// load_pipeline_config() validates the WHOLE graph before the first scan.
#include <map>
#include <string>
#include <vector>

#include "lvo/host/plugin_instance.hpp"
#include "lvo/host/plugin_registry.hpp"
#include "lvo/pose_time.hpp"

namespace lvo {

enum class NodeKind { Projector, Frontend, Lift, Rejector, Solver };
const char* node_kind_name(NodeKind kind);

/// Data types flowing along edges.
enum class PortType { Scan, Image, Matches2D, Correspondences3D, Inliers, Pose };
const char* port_type_name(PortType type);

/// The implicit source node every graph reads from: `scan` (its port `scan`, type Scan).
inline constexpr const char* kSourceNodeName = "scan";

struct NodeConfig {
  std::string name;
  NodeKind kind = NodeKind::Projector;
  std::string plugin;                      ///< empty for built-in kinds
  const host::PluginInfo* plugin_info = nullptr;
  host::ParamValues params;                ///< validated, defaults filled in
  /// input port -> source node names, in the order given (multi ports may have several)
  std::map<std::string, std::vector<std::string>> inputs;
};

/// Settings of the runner itself (top-level `runner:` section).
struct RunnerConfig {
  int min_inliers = 8;                  ///< fewer inliers than this -> fallback for that scan
  double max_step_translation_m = 10.0; ///< a larger step is treated as a failure
  double max_step_rotation_deg = 90.0;  ///< a larger rotation is treated as a failure
  bool deskew = false;                  ///< undistort each scan's xyz for the motion during its sweep
  bool deskew_two_pass = false;         ///< with deskew: deskew both scans again with the solved step, solve again
  bool fixed_lag_smoothing = false;     ///< with deskew: solve each step again once the next one is known
  bool smoothing_solve_again = true;    ///< with fixed_lag_smoothing: a second solve, not the solver's deskew response
  bool keyframes = false;               ///< match against the last keyframe instead of the previous scan
  double keyframe_max_translation_m = 1.0;  ///< a new keyframe once the scan is this far from the last
  double keyframe_max_rotation_deg = 10.0;  ///< ... or has rotated this much from it
  int keyframe_min_inliers = 100;       ///< ... or had fewer inliers than this against it
  bool keyframe_anchoring = false;      ///< scan-to-scan steps pulled towards registrations against a keyframe
  int anchor_every_scans = 4;           ///< with keyframe_anchoring: scans between registrations
  double anchor_rotation_gain = 0.35;     ///< ... fraction of the rotation difference removed per registration
  double anchor_translation_gain = 0.1;   ///< ... and of the translation difference
  /// When in its sweep each scan's pose is reported (fraction of the sweep after column 0; lvo/pose_time.hpp)
  double pose_time_fraction = kPoseTimeSweepFraction;
};

struct PipelineConfig {
  std::string file;                     ///< the YAML file (for messages)
  std::vector<std::string> plugin_dirs; ///< absolute, as resolved from the YAML
  std::vector<NodeConfig> nodes;        ///< in execution (topological) order
  std::string output_node;              ///< the solver node whose pose is the trajectory step
  RunnerConfig runner;

  const NodeConfig& node(const std::string& name) const;
};

/// Loads and validates `path`. Plugins are looked up in `registry`, which is first filled from
/// the YAML's plugin_dirs and the default search path. Throws ConfigError whose message names
/// the file, the line, the YAML path and what was expected, with a suggestion where one exists.
PipelineConfig load_pipeline_config(const std::string& path, host::PluginRegistry& registry);

/// Same, for YAML text already in memory (`path` is used for messages and relative plugin_dirs).
PipelineConfig parse_pipeline_config(const std::string& yaml_text, const std::string& path,
                                     host::PluginRegistry& registry);

/// Parameter schema of the built-in `lift` node (same validation as plugin parameters).
const std::vector<host::ParamInfo>& lift_node_params();
/// Parameter schema of the `runner:` section.
const std::vector<host::ParamInfo>& runner_params();

}  // namespace lvo
