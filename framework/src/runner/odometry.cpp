#include "lvo/runner/odometry.hpp"

#include <spdlog/spdlog.h>

#include "lvo/pose_time.hpp"

namespace lvo {

Odometry::Odometry(const PipelineConfig& config)
    : pipeline_(config), pose_time_fraction_(config.runner.pose_time_fraction) {}

ScanRecord Odometry::process(std::shared_ptr<const LidarScan> scan) { return finish(prepare(std::move(scan))); }

ScanRecord Odometry::finish(ProjectedScan projected) {
  ScanRecord rec;
  rec.scan_index = projected.scan().scan_index;
  rec.timestamp_s = static_cast<double>(pose_time_ns(projected.scan(), pose_time_fraction_)) * 1e-9;
  const double scan_time_s = static_cast<double>(projected.scan().timestamp_ns()) * 1e-9;
  const double dt_s = scans_ ? scan_time_s - t_prev_s_ : 0.0;
  const std::optional<Eigen::Matrix4d> predicted = motion_.predict(dt_s);

  rec.step = pipeline_.step(std::move(projected), predicted);
  rec.status = "first";
  if (rec.step.has_step && rec.step.ok) {
    rec.status = "ok";
    motion_.update(rec.step.T_prev_cur, dt_s);
  } else if (rec.step.has_step) {
    // Never an unflagged identity: predict from the last good motion (identity only if none yet).
    rec.status = "fallback";
    rec.step.T_prev_cur = predicted.value_or(Eigen::Matrix4d::Identity());
    rec.step.T_prev_cur_at_pose_time = rec.step.T_prev_cur;  // the same at constant velocity
    rec.step.T_scan_pose.setIdentity();
    spdlog::warn("scan {}: step failed ({}); using the constant-velocity prediction", rec.scan_index, rec.step.failure);
  }
  if (rec.step.T_prev_cur_at_pose_time_previous_smoothed && previous_ok_) {
    T_world_sensor_ = T_world_previous_ * *rec.step.T_prev_cur_at_pose_time_previous_smoothed;
    rec.T_world_sensor_previous = T_world_sensor_;
  }
  T_world_previous_ = T_world_sensor_;
  previous_ok_ = rec.status == "ok";
  T_world_sensor_ = T_world_sensor_ * rec.step.T_prev_cur_at_pose_time;
  rec.T_world_sensor = T_world_sensor_;
  ++scans_;
  t_prev_s_ = scan_time_s;
  return rec;
}

void Odometry::reset() {
  pipeline_.reset();
  motion_.reset();
  T_world_sensor_ = T_world_previous_ = Eigen::Matrix4d::Identity();
  previous_ok_ = false;
  t_prev_s_ = 0;
  scans_ = 0;
}

}  // namespace lvo
