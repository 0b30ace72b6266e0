#include "lvo/pipeline/deskew.hpp"

#include <algorithm>

#include <Eigen/Geometry>

#include "lvo/pose_time.hpp"
#include "pipeline/rotation_vector.hpp"

namespace lvo {

bool can_deskew(const LidarScan& scan) {
  if (scan.width <= 0 || static_cast<int>(scan.column_timestamp_ns.size()) != scan.width) return false;
  const auto [lo, hi] = std::minmax_element(scan.column_timestamp_ns.begin(), scan.column_timestamp_ns.end());
  return *hi > *lo;
}

SweepVelocity velocity_of_step(const Eigen::Matrix4d& T_prev_cur, double dt_s) {
  SweepVelocity v;
  if (!(dt_s > 0.0)) return v;
  v.angular_rad_per_s = rotation_vector_of(T_prev_cur.topLeftCorner<3, 3>()) / dt_s;
  v.linear_m_per_s = T_prev_cur.topRightCorner<3, 1>() / dt_s;
  return v;
}

Eigen::Matrix4d sweep_pose(const SweepVelocity& velocity, double tau_s, double sweep_s) {
  const double bend_s2 = 0.5 * tau_s * (tau_s - sweep_s);
  const Eigen::Vector3d rotvec = velocity.angular_rad_per_s * tau_s + velocity.angular_change_rad_per_s2 * bend_s2;
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = rotation_of(rotvec);
  T.topRightCorner<3, 1>() = velocity.linear_m_per_s * tau_s + velocity.linear_change_m_per_s2 * bend_s2;
  return T;
}

Eigen::Matrix4d T_scan_pose(const LidarScan& scan, const SweepVelocity& velocity, double pose_time_fraction) {
  if (!can_deskew(scan)) return Eigen::Matrix4d::Identity();
  const int64_t t0_ns = scan.timestamp_ns();
  const int64_t last_ns = *std::max_element(scan.column_timestamp_ns.begin(), scan.column_timestamp_ns.end());
  const double tau_s = static_cast<double>(pose_time_ns(t0_ns, last_ns, pose_time_fraction) - t0_ns) * 1e-9;
  return sweep_pose(velocity, tau_s, static_cast<double>(last_ns - t0_ns) * 1e-9);
}

void deskew_scan(const LidarScan& scan, const SweepVelocity& velocity, LidarScan& out) {
  out = scan;  // vector assignment keeps out's capacity: no allocation once warmed up
  if (!can_deskew(scan)) return;
  // One transform per staggered column (all beams of a column fire together): pose of the
  // sensor at the column's time in the frame of the sensor at the scan time.
  const int W = scan.width, H = scan.height;
  // Per-thread scratch: sized once, no allocation per scan.
  thread_local std::vector<Eigen::Matrix3f> R_scan_column;
  thread_local std::vector<Eigen::Vector3f> t_scan_column;
  R_scan_column.resize(static_cast<size_t>(W));
  t_scan_column.resize(static_cast<size_t>(W));
  const int64_t t0_ns = scan.timestamp_ns();
  const int64_t last_ns = *std::max_element(scan.column_timestamp_ns.begin(), scan.column_timestamp_ns.end());
  const double sweep_s = static_cast<double>(last_ns - t0_ns) * 1e-9;
  for (int m = 0; m < W; ++m) {
    const double tau_s = static_cast<double>(scan.column_timestamp_ns[static_cast<size_t>(m)] - t0_ns) * 1e-9;
    const Eigen::Matrix4d T = sweep_pose(velocity, tau_s, sweep_s);
    R_scan_column[static_cast<size_t>(m)] = T.topLeftCorner<3, 3>().cast<float>();
    t_scan_column[static_cast<size_t>(m)] = T.topRightCorner<3, 1>().cast<float>();
  }
  for (int r = 0; r < H; ++r) {
    const int shift = (scan.sensor && r < static_cast<int>(scan.sensor->pixel_shift_by_row.size()))
                          ? scan.sensor->pixel_shift_by_row[static_cast<size_t>(r)]
                          : 0;
    for (int c = 0; c < W; ++c) {
      const size_t i = static_cast<size_t>(r) * W + c;
      if (!scan.valid[i]) continue;
      int m = (c - shift) % W;  // the staggered column this pixel was fired in
      if (m < 0) m += W;
      float* p = &out.xyz_m[3 * i];
      const Eigen::Vector3f q = R_scan_column[static_cast<size_t>(m)] * Eigen::Map<const Eigen::Vector3f>(p) +
                                t_scan_column[static_cast<size_t>(m)];
      p[0] = q.x();
      p[1] = q.y();
      p[2] = q.z();
    }
  }
}

}  // namespace lvo
