#pragma once
// The per-scan logic of `lvo run`, shared by `lvo bench`: pipeline step, constant-velocity hint,
// flagged fallback, pose accumulation. One ScanRecord per scan is exactly what the runner writes
// (trajectory line + diagnostics line), so the benchmark reads the same timing the diagnostics
// CSV has, with no second instrumentation.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "lvo/graph/pipeline_config.hpp"
#include "lvo/pipeline/pipeline.hpp"
#include "lvo/runner/motion_model.hpp"

namespace lvo {

/// What happened to one scan.
struct ScanRecord {
  uint64_t scan_index = 0;
  double timestamp_s = 0;  ///< the scan's pose time (lvo/pose_time.hpp), what T_world_sensor holds at
  std::string status;  ///< "first", "ok" or "fallback" (diagnostics.csv)
  StepResult step;     ///< for a fallback, step.T_prev_cur is the prediction actually used
  Eigen::Matrix4d T_world_sensor = Eigen::Matrix4d::Identity();  ///< os_sensor at the pose time, first scan's frame
  /// runner.fixed_lag_smoothing: the previous scan's pose, revised (step.T_prev_cur_previous_smoothed);
  /// T_world_sensor already follows from it. Writers hold each pose back one scan for this.
  std::optional<Eigen::Matrix4d> T_world_sensor_previous;
};

class Odometry {
 public:
  explicit Odometry(const PipelineConfig& config);

  /// One scan, single thread: finish(prepare(scan)).
  ScanRecord process(std::shared_ptr<const LidarScan> scan);

  /// The half that only needs the scan (projection); may run one scan ahead on another thread.
  ProjectedScan prepare(std::shared_ptr<const LidarScan> scan) { return pipeline_.project(std::move(scan)); }
  /// The rest, in scan order: prediction, features .. solver, fallback, pose.
  ScanRecord finish(ProjectedScan projected);

  /// A new sequence: pipeline state, motion model and pose start over.
  void reset();

  Pipeline& pipeline() { return pipeline_; }
  uint64_t scans() const { return scans_; }

 private:
  Pipeline pipeline_;
  double pose_time_fraction_;  // runner.pose_time_fraction
  ConstantVelocity motion_;
  Eigen::Matrix4d T_world_sensor_ = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d T_world_previous_ = Eigen::Matrix4d::Identity();  // the scan before the last's pose
  bool previous_ok_ = false;  // the last scan's step was "ok" (its pose may be revised)
  double t_prev_s_ = 0;  // scan time of the last scan
  uint64_t scans_ = 0;  // since the last reset
};

/// Runs `produce` (returns the next item, or nullopt at the end) and `consume` over a stream of
/// items. threads <= 1: alternately on the calling thread. threads >= 2: produce runs on a
/// worker thread up to `depth` items ahead of consume, which stays on the calling thread; items
/// are consumed in production order, so the results are those of the single-thread run. An
/// exception in either side stops both and is rethrown here.
template <class T>
void run_two_stage(int threads, const std::function<std::optional<T>()>& produce, const std::function<void(T&&)>& consume,
                   int depth = 2);

}  // namespace lvo

#include "lvo/runner/two_stage.inl"
