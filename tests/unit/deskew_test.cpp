// Motion deskew (lvo/pipeline/deskew.hpp): a scan rendered from a sensor moving at a known
// constant velocity must come back to the points as seen from the pose at the scan time.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include <Eigen/Geometry>

#include "lvo/pipeline/deskew.hpp"
#include "lvo/pose_time.hpp"

namespace {

constexpr int kRows = 8, kCols = 256;
constexpr int64_t kScanStart_ns = 5'000'000'000;
constexpr double kSweep_s = 0.1;

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double a = w.norm();
  return a > 1e-15 ? Eigen::AngleAxisd(a, w / a).toRotationMatrix() : Eigen::Matrix3d::Identity();
}

/// A world point per pixel (a room-sized sphere of directions) seen from a sensor moving at
/// `velocity` during the sweep (staggered rows, so pixels of one column fire at different times).
struct MovingScan {
  lvo::LidarScan scan;
  std::vector<Eigen::Vector3d> world;  // in the sensor frame at the scan time
};

MovingScan render(const lvo::SweepVelocity& velocity) {
  MovingScan m;
  lvo::LidarScan& s = m.scan;
  s.height = kRows;
  s.width = kCols;
  auto sensor = std::make_shared<lvo::SensorInfo>();
  sensor->pixel_shift_by_row.resize(kRows);
  for (int r = 0; r < kRows; ++r) sensor->pixel_shift_by_row[r] = (r % 4) * 6 - 9;  // OS-like stagger
  s.sensor = sensor;
  s.column_timestamp_ns.resize(kCols);
  for (int c = 0; c < kCols; ++c)
    s.column_timestamp_ns[c] = kScanStart_ns + static_cast<int64_t>(std::llround(c * kSweep_s * 1e9 / kCols));
  s.xyz_m.resize(3 * kRows * kCols);
  s.range_m.resize(kRows * kCols);
  s.valid.assign(kRows * kCols, 1);
  m.world.resize(kRows * kCols);
  for (int r = 0; r < kRows; ++r)
    for (int c = 0; c < kCols; ++c) {
      const double azimuth = M_PI - 2.0 * M_PI * (c + 0.5) / kCols, elevation = 0.3 - 0.6 * r / (kRows - 1);
      const double range_m = 4.0 + 3.0 * std::sin(3.0 * azimuth) + r;
      const Eigen::Vector3d X = range_m * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                                          std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
      const size_t i = static_cast<size_t>(r) * kCols + c;
      m.world[i] = X;
      const double tau_s = static_cast<double>(s.pixel_timestamp_ns(r, c) - s.timestamp_ns()) * 1e-9;
      // Pose at tau in the scan-time frame: R = Exp(w tau + cw b), t = v tau + cv b with
      // b = tau (tau - D) / 2 (D: the last column's time); the sensor sees R^T (X - t).
      const double sweep_s = static_cast<double>(s.column_timestamp_ns.back() - s.timestamp_ns()) * 1e-9;
      const double b_s2 = 0.5 * tau_s * (tau_s - sweep_s);
      const Eigen::Vector3d p =
          exp_so3(velocity.angular_rad_per_s * tau_s + velocity.angular_change_rad_per_s2 * b_s2).transpose() *
          (X - velocity.linear_m_per_s * tau_s - velocity.linear_change_m_per_s2 * b_s2);
      for (int k = 0; k < 3; ++k) s.xyz_m[3 * i + k] = static_cast<float>(p[k]);
      s.range_m[i] = static_cast<float>(p.norm());
    }
  return m;
}

double max_error_m(const lvo::LidarScan& s, const std::vector<Eigen::Vector3d>& world) {
  double worst = 0.0;
  for (size_t i = 0; i < world.size(); ++i)
    worst = std::max(worst, (Eigen::Vector3d(s.xyz_m[3 * i], s.xyz_m[3 * i + 1], s.xyz_m[3 * i + 2]) - world[i]).norm());
  return worst;
}

lvo::SweepVelocity walking() {
  lvo::SweepVelocity v;
  v.angular_rad_per_s = Eigen::Vector3d(0.15, -0.25, 0.6);  // pitching, rolling and turning
  v.linear_m_per_s = Eigen::Vector3d(1.4, 0.2, -0.1);
  return v;
}

TEST(Deskew, UndoesConstantVelocityMotionDuringTheSweep) {
  const MovingScan m = render(walking());
  ASSERT_GT(max_error_m(m.scan, m.world), 0.1);  // the distortion is real: >10 cm at the sweep's end
  lvo::LidarScan out;
  lvo::deskew_scan(m.scan, walking(), out);
  EXPECT_LT(max_error_m(out, m.world), 1e-5);  // float precision
  EXPECT_EQ(out.range_m, m.scan.range_m);      // only xyz change
}

// A hand-held sensor's pitch rate swings by ~10 deg/s within one sweep.
TEST(Deskew, UndoesAVelocityThatChangesWithinTheSweep) {
  lvo::SweepVelocity v = walking();
  v.angular_change_rad_per_s2 = Eigen::Vector3d(0.5, 3.0, -1.0);
  v.linear_change_m_per_s2 = Eigen::Vector3d(0.3, -0.5, 2.0);
  const MovingScan m = render(v);
  lvo::LidarScan out;
  lvo::deskew_scan(m.scan, walking(), out);  // the mean velocity alone: the middle of the sweep stays bent
  const double mean_only_m = max_error_m(out, m.world);
  EXPECT_GT(mean_only_m, 0.01);
  lvo::deskew_scan(m.scan, v, out);
  EXPECT_LT(max_error_m(out, m.world), 1e-5);
}

TEST(Deskew, WrongVelocityLeavesTheDifference) {
  const MovingScan m = render(walking());
  lvo::SweepVelocity half = walking();
  half.angular_rad_per_s *= 0.5;
  half.linear_m_per_s *= 0.5;
  lvo::LidarScan out;
  lvo::deskew_scan(m.scan, half, out);
  const double residual = max_error_m(out, m.world), original = max_error_m(m.scan, m.world);
  EXPECT_GT(residual, 0.3 * original);
  EXPECT_LT(residual, 0.7 * original);
}

TEST(Deskew, StepMotionGivesItsMeanVelocity) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = exp_so3(Eigen::Vector3d(0.0, 0.0, 0.05));
  T.topRightCorner<3, 1>() = Eigen::Vector3d(0.14, 0.0, 0.0);
  const lvo::SweepVelocity v = lvo::velocity_of_step(T, 0.1);
  EXPECT_NEAR(v.angular_rad_per_s.z(), 0.5, 1e-12);
  EXPECT_NEAR(v.linear_m_per_s.x(), 1.4, 1e-12);
  EXPECT_EQ(lvo::velocity_of_step(T, 0.0).linear_m_per_s, Eigen::Vector3d::Zero());  // no time, no velocity
}

TEST(Deskew, WithoutTimestampsTheScanIsCopiedUnchanged) {
  MovingScan m = render(walking());
  std::fill(m.scan.column_timestamp_ns.begin(), m.scan.column_timestamp_ns.end(), kScanStart_ns);
  EXPECT_FALSE(lvo::can_deskew(m.scan));
  lvo::LidarScan out;
  lvo::deskew_scan(m.scan, walking(), out);
  EXPECT_EQ(out.xyz_m, m.scan.xyz_m);
  m.scan.column_timestamp_ns.clear();  // e.g. a KITTI folder
  EXPECT_FALSE(lvo::can_deskew(m.scan));
}

TEST(Deskew, InvalidPixelsAreLeftAlone) {
  MovingScan m = render(walking());
  m.scan.valid[5] = 0;
  lvo::LidarScan out;
  lvo::deskew_scan(m.scan, walking(), out);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(out.xyz_m[15 + k], m.scan.xyz_m[15 + k]);
}

// The trajectory's poses are at each scan's pose time (lvo/pose_time.hpp); the pipeline moves a
// scan-time pose there with the same sweep model deskew applies to the points.
TEST(PoseTimeDefinition, IsTheGaussNodeOfTheSweepAndTheSensorThereFollowsTheDeskewModel) {
  lvo::SweepVelocity v = walking();
  v.angular_change_rad_per_s2 = Eigen::Vector3d(0.5, 3.0, -1.0);
  v.linear_change_m_per_s2 = Eigen::Vector3d(0.3, -0.5, 2.0);
  MovingScan m = render(v);
  const int64_t last_ns = m.scan.column_timestamp_ns.back();
  const double sweep_s = static_cast<double>(last_ns - kScanStart_ns) * 1e-9;
  EXPECT_NEAR(lvo::kPoseTimeSweepFraction, 0.5 - 0.5 / std::sqrt(3.0), 1e-15);
  EXPECT_EQ(lvo::pose_time_ns(m.scan),
            kScanStart_ns + std::llround(lvo::kPoseTimeSweepFraction * static_cast<double>(last_ns - kScanStart_ns)));
  EXPECT_EQ(lvo::pose_time_ns(m.scan, 0.0), kScanStart_ns);
  EXPECT_EQ(lvo::pose_time_ns(m.scan, 1.0), last_ns);
  // The sensor at the pose time, in the scan-time frame, as render() moved it.
  const double tau_s = static_cast<double>(lvo::pose_time_ns(m.scan) - kScanStart_ns) * 1e-9;
  const double b_s2 = 0.5 * tau_s * (tau_s - sweep_s);
  const Eigen::Matrix4d T = lvo::T_scan_pose(m.scan, v, lvo::kPoseTimeSweepFraction);
  EXPECT_LT((T.topLeftCorner<3, 3>() - exp_so3(v.angular_rad_per_s * tau_s + v.angular_change_rad_per_s2 * b_s2)).norm(), 1e-12);
  EXPECT_LT((T.topRightCorner<3, 1>() - (v.linear_m_per_s * tau_s + v.linear_change_m_per_s2 * b_s2)).norm(), 1e-12);
  const double moved_m = T.topRightCorner<3, 1>().norm();
  EXPECT_GT(moved_m, 0.02);  // 21 ms at 1.4 m/s
  EXPECT_EQ(lvo::T_scan_pose(m.scan, v, 0.0), Eigen::Matrix4d::Identity()) << "fraction 0: the scan time";
  m.scan.column_timestamp_ns.clear();  // no column times: the pose is at the scan time
  EXPECT_EQ(lvo::pose_time_ns(m.scan), 0);
  EXPECT_EQ(lvo::T_scan_pose(m.scan, v, lvo::kPoseTimeSweepFraction), Eigen::Matrix4d::Identity());
}

}  // namespace
