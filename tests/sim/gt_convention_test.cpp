// Ground-truth convention: gt.tum/gt.kitti hold the pose of os_sensor in the first scan's frame,
// at and stamped with each scan's pose time (lvo/pose_time.hpp), exactly as `lvo run` writes
// trajectory.tum.
#include <cmath>

#include <gtest/gtest.h>

#include "lvo/eval/trajectory.hpp"
#include "lvo/pose_time.hpp"
#include "lvo/sim/recording.hpp"
#include "sim_test_helpers.hpp"
#include "support/test_data.hpp"

namespace {

using namespace lvo;
using namespace lvo::sim;

TEST(SimGroundTruth, PureTranslationHasTheExpectedSpacingInTheFirstScansFrame) {
  lvo::sim::test::RoomPlanes room;
  room.x_min = -20;
  room.x_max = 20;
  room.y_min = -20;
  room.y_max = 20;
  const auto scene = lvo::sim::test::room_scene(room, 0.4);
  const double yaw = 0.7;
  const Eigen::Vector3d v_world(0.9, -0.4, 0.05);  // m/s
  const Trajectory traj = constant_velocity_trajectory(lvo::sim::test::pose(1, 2, 0.2, yaw), v_world);
  SensorModelOptions o;
  o.threads = 2;
  const SensorModel model(lvo::sim::test::nominal_sensor(), *scene, traj, o, 3);
  lvo::test::TempDir dir("lvo_sim_gt");
  const SimSummary s = write_simulated_recording(model, 6, dir.path().string(), "gt test");

  const eval::Trajectory tum = eval::read_trajectory(s.files.gt_tum);
  const eval::Trajectory kitti = eval::read_trajectory(s.files.gt_kitti);
  ASSERT_EQ(tum.size(), 6u);
  ASSERT_EQ(kitti.size(), 6u);
  EXPECT_FALSE(kitti.has_timestamps());
  // Expected displacement per scan, in the first scan's os_sensor frame.
  const Eigen::Vector3d step = Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()) * v_world * 0.1;
  const auto scans = lvo::sim::test::read_scans(s.files.pcap, s.files.json);
  ASSERT_EQ(scans.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    SCOPED_TRACE("scan " + std::to_string(k));
    const Eigen::Matrix4d& T = tum.T_world_body[k];
    EXPECT_NEAR((T.topLeftCorner<3, 3>() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-8) << "no rotation";
    EXPECT_NEAR((T.topRightCorner<3, 1>() - static_cast<double>(k) * step).norm(), 0.0, 2e-6);
    EXPECT_NEAR((kitti.T_world_body[k] - T).norm(), 0.0, 2e-6) << "KITTI = TUM";
    // 1024 columns 97.656 us apart: the last fires 99.90 ms into the sweep, the pose time 21.11 ms.
    EXPECT_NEAR(tum.timestamps_s[k], 100.0 + 0.1 * static_cast<double>(k) + kPoseTimeSweepFraction * 0.0999023, 1e-6);
    EXPECT_NEAR(tum.timestamps_s[k], pose_time_ns(scans[k]) * 1e-9, 1e-9) << "the reader's scan's pose time";
    if (k > 0) {
      const double spacing = (T.topRightCorner<3, 1>() - tum.T_world_body[k - 1].topRightCorner<3, 1>()).norm();
      EXPECT_NEAR(spacing, v_world.norm() * 0.1, 2e-6);
    }
  }
  EXPECT_NEAR(s.path_length_m, 5 * v_world.norm() * 0.1, 1e-9);
}

TEST(SimGroundTruth, RotationIsExpressedInTheFirstScansFrame) {
  const auto scene = lvo::sim::test::room_scene({}, 0.4);
  const double rate = 0.8;  // rad/s
  const Trajectory traj = constant_velocity_trajectory(lvo::sim::test::pose(0, 0, 0, 1.2), Eigen::Vector3d::Zero(), rate);
  const SensorModel model(lvo::sim::test::nominal_sensor(), *scene, traj, SensorModelOptions{}, 3);
  lvo::test::TempDir dir("lvo_sim_gt");
  const SimSummary s = write_simulated_recording(model, 3, dir.path().string(), "gt test");
  const eval::Trajectory tum = eval::read_trajectory(s.files.gt_tum);
  ASSERT_EQ(tum.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const Eigen::Matrix3d R = tum.T_world_body[k].topLeftCorner<3, 3>();
    EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), rate * 0.1 * static_cast<double>(k), 1e-7);  // yaw relative to scan 0
    const double moved = tum.T_world_body[k].topRightCorner<3, 1>().norm();
    EXPECT_NEAR(moved, 0.0, 1e-6);
  }
}

TEST(SimGroundTruth, ThePoseIsTheOneAtThePoseTimeOrTheColumnZeroOneWithoutSweepMotion) {
  const auto scene = lvo::sim::test::room_scene({}, 0.4);
  const double accel_mps2 = 4.0;  // along x from rest: the pose at the pose time is not the one at column 0
  Trajectory traj;
  traj.name = "accelerating";
  traj.T_world_sensor = [accel_mps2](double t_s) {
    return Eigen::Isometry3d(Eigen::Translation3d(0.5 * accel_mps2 * t_s * t_s, 0.0, 0.0));
  };
  struct Case {
    const char* name;
    bool motion_during_sweep;
    double fraction;
  };
  for (const Case& c : {Case{"motion during the sweep", true, kPoseTimeSweepFraction},
                        Case{"no motion during the sweep", false, kPoseTimeSweepFraction},
                        Case{"--pose-time-fraction 0", true, 0.0}}) {
    SCOPED_TRACE(c.name);
    SensorModelOptions o;
    o.motion_during_sweep = c.motion_during_sweep;
    o.pose_time_fraction = c.fraction;
    const SensorModel model(lvo::sim::test::nominal_sensor(), *scene, traj, o, 3);
    lvo::test::TempDir dir("lvo_sim_gt");
    const SimSummary s = write_simulated_recording(model, 4, dir.path().string(), "gt test");
    const eval::Trajectory tum = eval::read_trajectory(s.files.gt_tum);
    ASSERT_EQ(tum.size(), 4u);
    const double pose_offset_s = c.fraction * 0.0999023;
    const double t0_s = c.motion_during_sweep ? pose_offset_s : 0.0;  // when the first pose holds
    for (std::size_t k = 0; k < 4; ++k) {
      const double t_s = 0.1 * static_cast<double>(k) + t0_s;
      const double x_m = 0.5 * accel_mps2 * (t_s * t_s - t0_s * t0_s);
      EXPECT_NEAR(tum.T_world_body[k](0, 3), x_m, 2e-6) << "scan " << k;
      EXPECT_NEAR(tum.timestamps_s[k], 100.0 + 0.1 * static_cast<double>(k) + pose_offset_s, 1e-6) << "scan " << k;
    }
  }
}

}  // namespace
