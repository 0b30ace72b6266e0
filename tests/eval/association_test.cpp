// Pairing GT and estimate: evo's nearest-stamp rule with tolerance and offset, index pairing.
#include <gtest/gtest.h>

#include "lvo/errors.hpp"
#include "lvo/eval/association.hpp"
#include "synthetic_trajectories.hpp"

namespace lvo::test {
namespace {

using eval::AssociationMode;
using eval::AssociationOptions;

std::string association_error(const eval::Trajectory& gt, const eval::Trajectory& est, const AssociationOptions& o) {
  try {
    eval::associate(gt, est, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Association, ToleranceKeepsOnlyCloseStamps) {
  // GT at 10 Hz; the estimate's stamps are off by 0, 5, 12, 9.9, 20 ms, ...
  const eval::Trajectory gt = make_trajectory(straight_line(10, 1.0), 100.0, 0.1, "gt");
  eval::Trajectory est = make_trajectory(straight_line(10, 1.0), 100.0, 0.1, "est");
  const double offsets_s[] = {0.0, 0.005, 0.012, 0.0099, 0.020, -0.003, -0.011, 0.0, 0.0, 0.0};
  for (size_t i = 0; i < 10; ++i) est.timestamps_s[i] += offsets_s[i];
  AssociationOptions o;  // default tolerance 0.01 s
  const eval::AssociatedPoses a = eval::associate(gt, est, o);
  EXPECT_EQ(a.mode, AssociationMode::Timestamp);
  EXPECT_EQ(a.gt_index, (std::vector<size_t>{0, 1, 3, 5, 7, 8, 9}));
  EXPECT_EQ(a.est_index, a.gt_index);
  EXPECT_NEAR(a.max_abs_time_diff_s, 0.0099, 1e-9);

  o.max_time_diff_s = 0.015;
  EXPECT_EQ(eval::associate(gt, est, o).size(), 9u);  // only the 20 ms one is dropped
}

TEST(Association, OffsetIsAddedToTheEstimate) {
  const eval::Trajectory gt = make_trajectory(straight_line(20, 1.0), 50.0, 0.1, "gt");
  const eval::Trajectory est = make_trajectory(straight_line(20, 1.0), 0.0, 0.1, "est");  // another clock
  AssociationOptions o;
  const std::string err = association_error(gt, est, o);
  EXPECT_NE(err.find("associated only 0 pose pair(s)"), std::string::npos) << err;
  EXPECT_NE(err.find("--t-offset"), std::string::npos) << err;
  o.time_offset_s = 50.0;
  const eval::AssociatedPoses a = eval::associate(gt, est, o);
  EXPECT_EQ(a.size(), 20u);
  EXPECT_NEAR(a.time_s.front(), 50.0, 1e-9);
}

TEST(Association, ShorterTrajectoryDrivesTheMatchAsInEvo) {
  // GT at 100 Hz, estimate at 10 Hz: every estimate pose finds its GT pose.
  const eval::Trajectory gt = make_trajectory(straight_line(101, 0.1), 0.0, 0.01, "gt");
  const eval::Trajectory est = make_trajectory(straight_line(11, 1.0), 0.0, 0.1, "est");
  const eval::AssociatedPoses a = eval::associate(gt, est, AssociationOptions{});
  ASSERT_EQ(a.size(), 11u);
  for (size_t i = 0; i < 11; ++i) {
    EXPECT_EQ(a.est_index[i], i);
    EXPECT_EQ(a.gt_index[i], 10 * i);
    EXPECT_NEAR(a.T_world_gt[i](0, 3), a.T_world_est[i](0, 3), 1e-9);
  }
}

TEST(Association, ByIndexNeedsEqualLengths) {
  eval::Trajectory gt = make_trajectory(straight_line(10, 1.0), 0, 0.1, "gt.txt");
  eval::Trajectory est = make_trajectory(straight_line(9, 1.0), 0, 0.1, "est.txt");
  gt.timestamps_s.clear();  // KITTI files have no stamps
  est.timestamps_s.clear();
  const std::string err = association_error(gt, est, AssociationOptions{});
  EXPECT_NE(err.find("GT gt.txt has 10 poses, estimate est.txt has 9"), std::string::npos) << err;
  EXPECT_NE(err.find("KITTI"), std::string::npos) << err;
  est = make_trajectory(straight_line(10, 1.0), 0, 0.1, "est.txt");
  est.timestamps_s.clear();
  const eval::AssociatedPoses a = eval::associate(gt, est, AssociationOptions{});
  EXPECT_EQ(a.mode, AssociationMode::Index);
  EXPECT_EQ(a.size(), 10u);
  EXPECT_DOUBLE_EQ(a.time_s[7], 7.0);
}

TEST(Association, TimestampModeRefusesAKittiFile) {
  eval::Trajectory gt = make_trajectory(straight_line(10, 1.0), 0, 0.1, "gt.kitti");
  gt.timestamps_s.clear();
  const eval::Trajectory est = make_trajectory(straight_line(10, 1.0), 0, 0.1, "est.tum");
  AssociationOptions o;
  o.mode = AssociationMode::Timestamp;
  const std::string err = association_error(gt, est, o);
  EXPECT_NE(err.find("gt.kitti: has no timestamps"), std::string::npos) << err;
  o.mode = AssociationMode::Auto;  // auto falls back to index for a file without stamps
  EXPECT_EQ(eval::associate(gt, est, o).mode, AssociationMode::Index);
}

// A sensor turning at a constant rate while moving at constant speed: pose at time t.
Eigen::Matrix4d turning_pose(double t_s) {
  const double yaw = 0.8 * t_s;
  return pose(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(), Eigen::Vector3d(1.3 * t_s, 0.2 * t_s, 0));
}

TEST(Association, InterpolatedGtIsThePoseAtTheEstimatesStamp) {
  // GT at 100 Hz; the estimate 21.3 ms into each 100 ms (like lvo run's pose times): the nearest
  // GT pose is 1.3 ms off, only interpolation gives the pose at the stamp.
  std::vector<Eigen::Matrix4d> gt_poses, est_poses;
  for (int i = 0; i <= 200; ++i) gt_poses.push_back(turning_pose(0.01 * i));
  eval::Trajectory gt = make_trajectory(gt_poses, 0.0, 0.01, "gt");
  eval::Trajectory est;
  est.path = "est";
  for (int k = 0; k < 19; ++k) {
    est.timestamps_s.push_back(0.1 * k + 0.0213);
    est.T_world_body.push_back(turning_pose(est.timestamps_s.back()));
  }
  AssociationOptions o;
  o.interpolate_gt = true;
  const eval::AssociatedPoses a = eval::associate(gt, est, o);
  ASSERT_EQ(a.size(), 19u);
  EXPECT_TRUE(a.gt_interpolated);
  // Constant turn rate and velocity: slerp and linear interpolation are exact.
  for (size_t i = 0; i < a.size(); ++i) EXPECT_LT((a.T_world_gt[i] - a.T_world_est[i]).norm(), 1e-9) << i;
  EXPECT_NEAR(a.max_abs_time_diff_s, 0.0013, 1e-6);
  // The nearest GT pose instead is 1.3 ms away: 1.7 mm and 0.06 deg off at this motion.
  o.interpolate_gt = false;
  const eval::AssociatedPoses nearest = eval::associate(gt, est, o);
  ASSERT_EQ(nearest.size(), 19u);
  EXPECT_GT((nearest.T_world_gt[3] - nearest.T_world_est[3]).norm(), 1e-3);
}

TEST(Association, InterpolationNeedsGtOnBothSidesCloseEnough) {
  std::vector<Eigen::Matrix4d> gt_poses;
  for (int i = 0; i <= 10; ++i) gt_poses.push_back(turning_pose(0.1 * i));
  eval::Trajectory gt = make_trajectory(gt_poses, 0.0, 0.1, "gt");
  gt.timestamps_s.erase(gt.timestamps_s.begin() + 5);  // a 0.2 s hole between 0.4 and 0.6 s
  gt.T_world_body.erase(gt.T_world_body.begin() + 5);
  eval::Trajectory est;
  est.path = "est";
  for (const double t : {-0.05, 0.05, 0.25, 0.45, 0.55, 0.95, 1.05}) {
    est.timestamps_s.push_back(t);
    est.T_world_body.push_back(turning_pose(t));
  }
  AssociationOptions o;
  o.interpolate_gt = true;
  o.max_gt_gap_s = 0.15;
  const eval::AssociatedPoses a = eval::associate(gt, est, o);
  EXPECT_EQ(a.est_index, (std::vector<size_t>{1, 2, 5}));  // not before or after the GT, nor across the hole
  o.max_gt_gap_s = 0.25;
  EXPECT_EQ(eval::associate(gt, est, o).est_index, (std::vector<size_t>{1, 2, 3, 4, 5}));
  o.time_offset_s = 50.0;  // another clock: nothing to interpolate at
  const std::string err = association_error(gt, est, o);
  EXPECT_NE(err.find("interpolated the GT at only 0 estimate stamp(s)"), std::string::npos) << err;
}

}  // namespace
}  // namespace lvo::test
