// Trajectories: the routes are smooth, walking has a walker's speed, bob and turns, the loop
// returns exactly to its start, crawl is slow, spin turns at 120 deg/s; RoundedPath geometry.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "lvo/sim/rounded_path.hpp"
#include "lvo/sim/scene_builders.hpp"
#include "lvo/sim/trajectory.hpp"

namespace {

using namespace lvo::sim;
using Eigen::Vector2d;

double yaw_of(const Eigen::Isometry3d& T) {
  const Eigen::Vector3d x = T.linear().col(0);
  return std::atan2(x.y(), x.x());
}

TEST(RoundedPath, SquareWithRoundedCornersHasTheExactLengthAndIsContinuous) {
  const double r = 2.0;
  const RoundedPath path({{0, 0}, {10, 0}, {10, 10}, {0, 10}}, true, r);
  EXPECT_NEAR(path.length_m(), 40.0 - 4 * (2 * r - std::numbers::pi * r / 2), 1e-9);
  double heading = path.heading_rad(0.0);
  Vector2d p = path.position(0.0);
  for (double s = 0.01; s < 2 * path.length_m(); s += 0.01) {
    const Vector2d q = path.position(s);
    ASSERT_NEAR((q - p).norm(), 0.01, 1e-6) << "unit speed along the path at s = " << s;
    ASSERT_LT(std::abs(path.heading_rad(s) - heading), 0.01 / r + 1e-9) << "no heading jump at s = " << s;
    p = q;
    heading = path.heading_rad(s);
  }
  EXPECT_NEAR(path.heading_rad(path.length_m()) - path.heading_rad(0), 2 * std::numbers::pi, 1e-9) << "one lap turns once";
  EXPECT_THROW(RoundedPath({{1, 1}}, false, 1.0), std::invalid_argument);
}

class LoopCloses : public ::testing::TestWithParam<SceneKind> {};

TEST_P(LoopCloses, EndPoseIsTheStartPose) {
  const auto scene = build_scene(GetParam(), 3);
  const double duration_s = 37.3;
  const Trajectory t = make_trajectory(TrajectoryKind::Loop, *scene, duration_s, 3);
  const Eigen::Isometry3d a = t.T_world_sensor(0.0), b = t.T_world_sensor(duration_s);
  EXPECT_LT((a.translation() - b.translation()).norm(), 1e-6);
  EXPECT_LT(Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle(), 1e-6);
  EXPECT_TRUE(t.handheld);
  // It did go somewhere in between.
  EXPECT_GT((t.T_world_sensor(0.5 * duration_s).translation() - a.translation()).norm(), 5.0);
}

INSTANTIATE_TEST_SUITE_P(Scenes, LoopCloses, ::testing::Values(SceneKind::Urban, SceneKind::Corridor, SceneKind::Field),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(Walk, HasAWalkersSpeedBobAndTurns) {
  const auto scene = build_scene(SceneKind::Urban, 1);
  const Trajectory t = make_trajectory(TrajectoryKind::Walk, *scene, 30.0, 1);
  double path = 0, z_min = 1e9, z_max = -1e9, turned = 0;
  Eigen::Isometry3d prev = t.T_world_sensor(2.0);
  for (double s = 2.01; s <= 8.0; s += 0.01) {
    const Eigen::Isometry3d T = t.T_world_sensor(s);
    path += (T.translation() - prev.translation()).head<2>().norm();
    z_min = std::min(z_min, T.translation().z());
    z_max = std::max(z_max, T.translation().z());
    prev = T;
  }
  const double speed = path / 6.0;
  EXPECT_GT(speed, 1.0);
  EXPECT_LT(speed, 1.6);
  // Along the flat sidewalk: bob and hand drift of a few centimetres, no more.
  EXPECT_GT(z_max - z_min, 0.02);
  EXPECT_LT(z_max - z_min, 0.2);
  // The route turns left up the stairs and climbs 1 m within the first 20 s.
  for (double s = 0.1; s <= 20.0; s += 0.1) turned += std::remainder(yaw_of(t.T_world_sensor(s)) - yaw_of(t.T_world_sensor(s - 0.1)), 2 * M_PI);
  EXPECT_GT(turned, 1.2);
  EXPECT_GT(t.T_world_sensor(20.0).translation().z() - t.T_world_sensor(2.0).translation().z(), 0.8);
  // Starts from standing.
  EXPECT_LT((t.T_world_sensor(0.1).translation() - t.T_world_sensor(0.0).translation()).norm(), 0.02);
}

// The height follows a smoothed ground: climbing the first 20 s (stairs and kerbs included) the
// sensor never moves vertically faster than a person climbing stairs. (Averaging a few point
// samples of the ground made it jump 3.5 cm in no time at every stair edge.)
TEST(Walk, ClimbsStairsWithoutJumps) {
  const auto scene = build_scene(SceneKind::Urban, 1);
  const Trajectory t = make_trajectory(TrajectoryKind::Walk, *scene, 30.0, 1);
  const double dt_s = 0.001;
  double max_vertical_speed_mps = 0;
  double z_prev = t.T_world_sensor(0.0).translation().z();
  for (double s = dt_s; s <= 20.0; s += dt_s) {
    const double z = t.T_world_sensor(s).translation().z();
    max_vertical_speed_mps = std::max(max_vertical_speed_mps, std::abs(z - z_prev) / dt_s);
    z_prev = z;
  }
  std::printf("walk: largest vertical speed in the first 20 s %.2f m/s\n", max_vertical_speed_mps);
  EXPECT_LT(max_vertical_speed_mps, 1.5);
}

TEST(Crawl, IsSlow) {
  const auto scene = build_scene(SceneKind::Field, 1);
  const Trajectory t = make_trajectory(TrajectoryKind::Crawl, *scene, 30.0, 1);
  const double moved = (t.T_world_sensor(20.0).translation() - t.T_world_sensor(10.0).translation()).head<2>().norm();
  EXPECT_NEAR(moved / 10.0, 0.2, 0.02);
  EXPECT_FALSE(t.handheld);
}

TEST(Spin, TurnsAt120DegreesPerSecondAtArmsLength) {
  const auto scene = build_scene(SceneKind::Corridor, 1);
  const Trajectory t = make_trajectory(TrajectoryKind::Spin, *scene, 10.0, 1);
  double turned = 0;
  for (double s = 2.0; s < 3.0 - 1e-9; s += 0.01)
    turned += std::remainder(yaw_of(t.T_world_sensor(s + 0.01)) - yaw_of(t.T_world_sensor(s)), 2 * M_PI);
  EXPECT_NEAR(turned * 180.0 / M_PI, 120.0, 6.0);  // hand wobble on top of the spin
  const Vector2d c = scene->paths.spin_center;
  for (double s = 0; s < 5; s += 0.37) EXPECT_NEAR((t.T_world_sensor(s).translation().head<2>() - c).norm(), 0.3, 0.05);
}

}  // namespace
