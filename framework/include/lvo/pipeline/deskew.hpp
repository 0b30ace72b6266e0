#pragma once
// Motion deskew: a spinning lidar fires its columns over the whole sweep (100 ms at 10 Hz), so
// while the sensor moves every column is measured from a different pose. Under constant
// velocity each point is moved into the sensor frame at the scan time (LidarScan::timestamp_ns,
// the time of the trajectory pose), which is what lifting and refinement assume.
#include <vector>

#include <Eigen/Core>

#include "lvo/lidar_scan.hpp"

namespace lvo {

/// Velocity of the sensor during one sweep, in its own frame at the scan time: the mean over the
/// sweep and how fast it changes. The point fired tau s after the scan time is moved by
///   rotation vector  angular * tau + angular_change * tau (tau - D) / 2
///   translation      linear  * tau + linear_change  * tau (tau - D) / 2
/// (D = the sweep's duration): a velocity linear in time whose displacement over the whole
/// sweep is the mean's, so the change bends only the middle of the sweep.
struct SweepVelocity {
  Eigen::Vector3d angular_rad_per_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear_m_per_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_change_rad_per_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear_change_m_per_s2 = Eigen::Vector3d::Zero();
};

/// The constant velocity that moves the sensor by T_prev_cur (p_prev = T_prev_cur * p_cur) in dt_s.
SweepVelocity velocity_of_step(const Eigen::Matrix4d& T_prev_cur, double dt_s);

/// True if `scan` has the per-column timestamps deskew needs (a sweep of non-zero duration).
bool can_deskew(const LidarScan& scan);

/// Pose of the sensor tau_s after the scan time in its frame at the scan time, for a sensor
/// moving as `velocity` says over a sweep of sweep_s: the transform deskew applies to a point
/// fired at tau_s (p_scan_time = T p_fired).
Eigen::Matrix4d sweep_pose(const SweepVelocity& velocity, double tau_s, double sweep_s);

/// The sensor at the scan's pose time (lvo/pose_time.hpp) in its frame at the scan time, moving
/// as `velocity` says; identity for a scan without the column times deskew needs.
Eigen::Matrix4d T_scan_pose(const LidarScan& scan, const SweepVelocity& velocity, double pose_time_fraction);

/// `out` = `scan` with xyz_m undistorted to scan.timestamp_ns() for a sensor moving at
/// `velocity` (SweepVelocity says how each point moves). Reuses out's buffers.
void deskew_scan(const LidarScan& scan, const SweepVelocity& velocity, LidarScan& out);

}  // namespace lvo
