// TUM / KITTI reading: round trips, auto-detection and clear errors naming file and line.
#include <gtest/gtest.h>

#include "lvo/errors.hpp"
#include "lvo/eval/trajectory.hpp"
#include "support/test_data.hpp"
#include "synthetic_trajectories.hpp"

namespace lvo::test {
namespace {

using eval::read_trajectory;
using eval::TrajectoryFormat;

std::vector<Eigen::Matrix4d> some_poses() {
  std::vector<Eigen::Matrix4d> poses;
  for (int i = 0; i < 5; ++i) {
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.05 * i, Eigen::Vector3d::UnitX())).toRotationMatrix();
    poses.push_back(pose(R, Eigen::Vector3d(1.5 * i, -0.25 * i, 0.125 * i)));
  }
  return poses;
}

/// The InputError message of reading `text` as a file, or "" when it reads fine.
std::string read_error(const std::string& text, TrajectoryFormat format = TrajectoryFormat::Auto) {
  TempDir dir;
  const std::string path = (dir.path() / "traj.txt").string();
  write_file(path, text);
  try {
    read_trajectory(path, format);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TrajectoryIo, TumRoundTripKeepsStampsAndPoses) {
  TempDir dir;
  const std::string path = (dir.path() / "a.tum").string();
  write_file(path, tum_text(some_poses(), 1000.0, 0.1));
  const eval::Trajectory t = read_trajectory(path);
  EXPECT_EQ(t.format, TrajectoryFormat::Tum);
  ASSERT_EQ(t.size(), 5u);
  ASSERT_EQ(t.timestamps_s.size(), 5u);
  EXPECT_NEAR(t.timestamps_s[3], 1000.3, 1e-9);
  for (size_t i = 0; i < 5; ++i) EXPECT_LT((t.T_world_body[i] - some_poses()[i]).cwiseAbs().maxCoeff(), 1e-9) << i;
}

TEST(TrajectoryIo, KittiRoundTripHasNoStamps) {
  TempDir dir;
  const std::string path = (dir.path() / "a.txt").string();
  write_file(path, kitti_text(some_poses()));
  const eval::Trajectory t = read_trajectory(path);
  EXPECT_EQ(t.format, TrajectoryFormat::Kitti);
  EXPECT_FALSE(t.has_timestamps());
  ASSERT_EQ(t.size(), 5u);
  for (size_t i = 0; i < 5; ++i) EXPECT_LT((t.T_world_body[i] - some_poses()[i]).cwiseAbs().maxCoeff(), 1e-9) << i;
  EXPECT_EQ(eval::detect_trajectory_format(path), TrajectoryFormat::Kitti);
}

TEST(TrajectoryIo, TumQuaternionIsXyzwHamilton) {
  // 90 deg about z: qz = qw = sqrt(1/2); x axis of the body maps to world +y.
  const eval::Trajectory t = [] {
    TempDir dir;
    const std::string path = (dir.path() / "q.tum").string();
    write_file(path, "0 1 2 3 0 0 0.7071067811865476 0.7071067811865476\n1 1 2 3 0 0 0 1\n");
    return read_trajectory(path);
  }();
  EXPECT_NEAR(t.T_world_body[0](1, 0), 1.0, 1e-12);
  EXPECT_NEAR(t.T_world_body[0](0, 1), -1.0, 1e-12);
  EXPECT_DOUBLE_EQ(t.T_world_body[0](2, 3), 3.0);
}

TEST(TrajectoryIo, CommentsAndBlankLinesAreSkippedAndLinesCountedForErrors) {
  const std::string err = read_error("# header\n\n0 0 0 0 0 0 0 1\n# note\n0.1 0 0 0 0 0 0\n");
  EXPECT_NE(err.find("traj.txt:5:"), std::string::npos) << err;
  EXPECT_NE(err.find("expected 8 numbers, found 7"), std::string::npos) << err;
}

TEST(TrajectoryIo, NonNumberNamesLineAndColumn) {
  const std::string err = read_error("0 0 0 0 0 0 0 1\n0.1 0 abc 0 0 0 0 1\n");
  EXPECT_NE(err.find("traj.txt:2: column 3: 'abc' is not a number"), std::string::npos) << err;
}

TEST(TrajectoryIo, NonFiniteValueIsRejected) {
  const std::string err = read_error("0 0 0 0 0 0 0 1\n0.1 nan 0 0 0 0 0 1\n");
  EXPECT_NE(err.find("traj.txt:2: column 2: non-finite"), std::string::npos) << err;
}

TEST(TrajectoryIo, UnknownColumnCountAsksForFormat) {
  const std::string err = read_error("0 0 0 0 0 0\n");
  EXPECT_NE(err.find("traj.txt:1: cannot tell the trajectory format from 6 columns"), std::string::npos) << err;
  EXPECT_NE(err.find("--format"), std::string::npos) << err;
}

TEST(TrajectoryIo, ExplicitFormatChecksEveryRow) {
  const std::string err = read_error(tum_text(some_poses()), TrajectoryFormat::Kitti);
  EXPECT_NE(err.find("traj.txt:2: expected 12 numbers, found 8"), std::string::npos) << err;
}

TEST(TrajectoryIo, NonUnitQuaternionIsRejected) {
  const std::string err = read_error("0 0 0 0 0 0 0 2\n");
  EXPECT_NE(err.find("traj.txt:1: quaternion"), std::string::npos) << err;
  EXPECT_NE(err.find("norm 2"), std::string::npos) << err;
}

TEST(TrajectoryIo, NonRotationKittiMatrixIsRejected) {
  EXPECT_NE(read_error("2 0 0 0 0 1 0 0 0 0 1 0\n").find("traj.txt:1: the 3x3 part is not a rotation"), std::string::npos);
  // A reflection is orthonormal but not a rotation.
  EXPECT_NE(read_error("-1 0 0 0 0 1 0 0 0 0 1 0\n").find("not a rotation"), std::string::npos);
}

TEST(TrajectoryIo, TimestampsMustIncrease) {
  const std::string err = read_error("1 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n");
  EXPECT_NE(err.find("traj.txt:2: timestamp 1 is not after"), std::string::npos) << err;
}

TEST(TrajectoryIo, EmptyAndMissingFilesAreInputErrors) {
  EXPECT_NE(read_error("# only a comment\n").find("no poses"), std::string::npos);
  EXPECT_THROW(read_trajectory("/nonexistent/dir/traj.tum"), InputError);
}

TEST(TrajectoryIo, FormatNamesParse) {
  EXPECT_EQ(eval::parse_trajectory_format("kitti"), TrajectoryFormat::Kitti);
  EXPECT_EQ(eval::parse_trajectory_format("tum"), TrajectoryFormat::Tum);
  EXPECT_THROW(eval::parse_trajectory_format("euroc"), ConfigError);
}

}  // namespace
}  // namespace lvo::test
