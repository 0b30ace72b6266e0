#pragma once
// Motion deskew: a spinning lidar fires its columns over the whole sweep (100 ms at 10 Hz), so
// while the sensor moves every column is measured from a different pose. Under constant
// velocity each point is moved into the sensor frame at the scan time (LidarScan::timestamp_ns,
// the time of the trajectory pose), which is what lifting and refinement assume.
#include <vector>

#include <Eigen/Core>

#include "lvo/lidar_scan.hpp"

namespace lvo {

/// Velocity of the sensor during one sweep, in its own frame at the scan time.
struct SweepVelocity {
  Eigen::Vector3d angular_rad_per_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear_m_per_s = Eigen::Vector3d::Zero();
};

/// The constant velocity that moves the sensor by T_prev_cur (p_prev = T_prev_cur * p_cur) in dt_s.
SweepVelocity velocity_of_step(const Eigen::Matrix4d& T_prev_cur, double dt_s);

/// True if `scan` has the per-column timestamps deskew needs (a sweep of non-zero duration).
bool can_deskew(const LidarScan& scan);

/// `out` = `scan` with xyz_m undistorted to scan.timestamp_ns() for a sensor moving at
/// `velocity`: the point fired tau seconds after it is moved by the rotation vector
/// angular * tau and the translation linear * tau. Reuses out's buffers.
void deskew_scan(const LidarScan& scan, const SweepVelocity& velocity, LidarScan& out);

}  // namespace lvo
