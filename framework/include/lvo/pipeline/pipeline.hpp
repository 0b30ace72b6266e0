#pragma once
// Executes a validated pipeline graph on consecutive scans: one call per scan, each node one
// plugin call with plain data (ARCHITECTURE.md "The data path").
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "lvo/graph/pipeline_config.hpp"
#include "lvo/lidar_scan.hpp"

namespace lvo {

/// Wall time per stage for one scan, summed over the nodes of each kind, milliseconds.
struct StageTimes {
  double project_ms = 0;
  double deskew_ms = 0;  ///< motion deskew of the scan (runner.deskew)
  double detect_ms = 0;  ///< reported by the frontend (0 if it does not measure)
  double match_ms = 0;   ///< whole frontend call minus detect_ms
  double lift_ms = 0;
  double reject_ms = 0;
  double solve_ms = 0;
  double total_ms = 0;
};

/// What the pipeline made of one scan.
struct StepResult {
  bool has_step = false;  ///< false for the first scan (nothing to match against)
  bool ok = false;        ///< a pose was estimated and passed the sanity checks
  std::string failure;    ///< why not ok (empty when ok)
  Eigen::Matrix4d T_prev_cur = Eigen::Matrix4d::Identity();  ///< p_prev = T_prev_cur * p_cur (os_sensor frames at the scan times)
  /// The same step between the two scans' pose times (lvo/pose_time.hpp): what the trajectory
  /// chains (with keyframe anchoring, corrected). T_prev_cur is what the stages work with.
  Eigen::Matrix4d T_prev_cur_at_pose_time = Eigen::Matrix4d::Identity();
  /// This scan's sensor at its pose time in its frame at the scan time (identity if not deskewed).
  Eigen::Matrix4d T_scan_pose = Eigen::Matrix4d::Identity();
  size_t num_features_prev = 0, num_features_cur = 0;
  size_t num_matches = 0, num_lifted = 0, num_inliers = 0;
  double rmse_m = 0, condition = 0;
  bool deskewed = false;        ///< the scan's xyz were motion-deskewed before matching
  uint64_t keyframe_index = 0;  ///< scan_index of the reference this scan was matched against
  bool new_keyframe = false;    ///< this scan is the reference of the next step
  /// runner.fixed_lag_smoothing: the PREVIOUS step (the scan before the last -> the last) solved
  /// again now that this step's motion is known; replaces the one returned a scan ago. Between
  /// the scan times, and between the pose times (with keyframe anchoring, and its correction).
  std::optional<Eigen::Matrix4d> T_prev_cur_previous_smoothed;
  std::optional<Eigen::Matrix4d> T_prev_cur_at_pose_time_previous_smoothed;
  StageTimes times;  ///< includes the smoothing pass
};

/// A scan with the images its projector nodes made of it: the first half of Pipeline::process.
/// Projection needs neither the motion hint nor the previous step's result, so a pipelined
/// runner makes the ProjectedScan of scan k+1 on one thread while step() of scan k runs on
/// another (each plugin instance is still called from one thread at a time).
class ProjectedScan {
 public:
  ProjectedScan();
  ~ProjectedScan();
  ProjectedScan(ProjectedScan&&) noexcept;
  ProjectedScan& operator=(ProjectedScan&&) noexcept;
  const LidarScan& scan() const;
  double project_ms() const;  ///< wall time of the projector calls

 private:
  friend class Pipeline;
  struct Data;
  std::unique_ptr<Data> data_;
};

class Pipeline {
 public:
  /// Creates one plugin instance per node. Throws ConfigError if a plugin refuses its params.
  explicit Pipeline(const PipelineConfig& config);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  /// Consumes the next scan. `T_prev_cur_predicted` (e.g. constant velocity) is passed to the
  /// stages as a hint. Recoverable problems (too few matches/inliers, degenerate geometry, an
  /// implausible step) give ok = false with the reason; InputError/PluginError propagate.
  StepResult process(LidarScan scan, const std::optional<Eigen::Matrix4d>& T_prev_cur_predicted);
  /// The same without copying a scan the caller keeps (e.g. preloaded scans of a benchmark).
  StepResult process(std::shared_ptr<const LidarScan> scan, const std::optional<Eigen::Matrix4d>& T_prev_cur_predicted);

  /// process() in two halves: project() runs the projector nodes only; step() runs the rest on
  /// the result. process(s, p) == step(project(s), p). project() of the next scan may run on
  /// another thread concurrently with step() of this one; calls of each half must come in
  /// scan order, and project() must not run concurrently with itself or reset().
  ProjectedScan project(std::shared_ptr<const LidarScan> scan);
  StepResult step(ProjectedScan projected, const std::optional<Eigen::Matrix4d>& T_prev_cur_predicted);

  /// Forget all state (the next scan starts a new sequence).
  void reset();

  /// The scan of the last process() call (kept for the next step), or nullptr before the first.
  const LidarScan* last_scan() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// View of a LidarScan for plugins (no copy; valid while `scan` lives).
lvo_scan_view make_scan_view(const LidarScan& scan);

}  // namespace lvo
