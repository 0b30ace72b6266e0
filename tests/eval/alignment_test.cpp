// Umeyama SE(3)/Sim(3) and origin alignment recover known transforms.
#include <random>

#include <gtest/gtest.h>

#include "lvo/errors.hpp"
#include "lvo/eval/alignment.hpp"
#include "synthetic_trajectories.hpp"

namespace lvo::test {
namespace {

using eval::AlignMode;

std::vector<Eigen::Matrix4d> random_walk(size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> step(0.0, 1.0);
  std::vector<Eigen::Matrix4d> poses;
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.1 * step(rng), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.05 * step(rng), Eigen::Vector3d::UnitY())).toRotationMatrix();
    T = T * pose(R, Eigen::Vector3d(1.0 + 0.2 * step(rng), 0.3 * step(rng), 0.1 * step(rng)));
    poses.push_back(T);
  }
  return poses;
}

/// gt = A * est with A = (scale, R, t): est is the gt seen from another world frame.
std::vector<Eigen::Matrix4d> transformed(const std::vector<Eigen::Matrix4d>& gt, const Eigen::Matrix3d& R,
                                         const Eigen::Vector3d& t, double scale) {
  std::vector<Eigen::Matrix4d> est;
  for (const Eigen::Matrix4d& G : gt)  // invert x_gt = s R x_est + t
    est.push_back(pose(R.transpose() * G.topLeftCorner<3, 3>(), R.transpose() * (G.topRightCorner<3, 1>() - t) / scale));
  return est;
}

const Eigen::Matrix3d kR = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitX())).toRotationMatrix();
const Eigen::Vector3d kT(5.0, -2.0, 1.5);

TEST(Alignment, Se3RecoversRotationAndTranslation) {
  const auto gt = random_walk(50, 1);
  const auto est = transformed(gt, kR, kT, 1.0);
  const eval::Alignment a = eval::align_trajectory(gt, est, AlignMode::SE3);
  EXPECT_LT((a.R_gt_est - kR).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((a.t_gt_est_m - kT).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_DOUBLE_EQ(a.scale, 1.0);
  const auto aligned = eval::apply_alignment(a, est);
  for (size_t i = 0; i < gt.size(); ++i) EXPECT_LT((aligned[i] - gt[i]).cwiseAbs().maxCoeff(), 1e-9) << i;
}

TEST(Alignment, Sim3RecoversScaleSe3DoesNot) {
  const auto gt = random_walk(50, 2);
  const auto est = transformed(gt, kR, kT, 1.25);
  const eval::Alignment sim3 = eval::align_trajectory(gt, est, AlignMode::Sim3);
  EXPECT_NEAR(sim3.scale, 1.25, 1e-9);
  EXPECT_LT((sim3.R_gt_est - kR).cwiseAbs().maxCoeff(), 1e-9);
  const eval::Alignment se3 = eval::align_trajectory(gt, est, AlignMode::SE3);
  EXPECT_DOUBLE_EQ(se3.scale, 1.0);
}

TEST(Alignment, NeverReturnsAReflection) {
  // Mirrored positions: the best orthogonal map is a reflection; Umeyama's S fixes det = +1.
  const auto gt = random_walk(30, 3);
  std::vector<Eigen::Matrix4d> mirrored = gt;
  for (auto& T : mirrored) T(1, 3) = -T(1, 3);
  const eval::Alignment a = eval::align_trajectory(gt, mirrored, AlignMode::SE3);
  EXPECT_NEAR(a.R_gt_est.determinant(), 1.0, 1e-9);
}

TEST(Alignment, OriginAndFirstNPoses) {
  const auto gt = random_walk(20, 4);
  auto est = transformed(gt, kR, kT, 1.0);
  const eval::Alignment origin = eval::align_trajectory(gt, est, AlignMode::Origin);
  EXPECT_LT((eval::apply_alignment(origin, est)[0] - gt[0]).cwiseAbs().maxCoeff(), 1e-9);
  // Corrupt the tail: aligning on the first 10 poses still recovers the transform exactly.
  for (size_t i = 10; i < est.size(); ++i) est[i](0, 3) += 3.0;
  const eval::Alignment first = eval::align_trajectory(gt, est, AlignMode::SE3, 10);
  EXPECT_EQ(first.num_poses_used, 10u);
  EXPECT_LT((first.t_gt_est_m - kT).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(eval::align_trajectory(gt, est, AlignMode::None).mode, AlignMode::None);
}

TEST(Alignment, CollinearPositionsTakeTheRotationFromTheOrientations) {
  // A straight run along x: positions cannot tell a rotation about x; the orientations can.
  std::vector<Eigen::Matrix4d> gt;
  for (int i = 0; i < 30; ++i)
    gt.push_back(pose(Eigen::AngleAxisd(0.05 * std::sin(0.3 * i), Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                      Eigen::Vector3d(0.5 * i, 0, 0)));
  const Eigen::Matrix3d R_about_line = Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const auto est = transformed(gt, R_about_line, kT, 1.0);
  const eval::Alignment a = eval::align_trajectory(gt, est, AlignMode::SE3);
  EXPECT_TRUE(a.degenerate_positions);
  EXPECT_LT((a.R_gt_est - R_about_line).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((a.t_gt_est_m - kT).cwiseAbs().maxCoeff(), 1e-9);
  const auto aligned = eval::apply_alignment(a, est);
  for (size_t i = 0; i < gt.size(); ++i) EXPECT_LT((aligned[i] - gt[i]).cwiseAbs().maxCoeff(), 1e-9) << i;
  // The same with scale.
  const eval::Alignment sim3 = eval::align_trajectory(gt, transformed(gt, R_about_line, kT, 2.0), AlignMode::Sim3);
  EXPECT_NEAR(sim3.scale, 2.0, 1e-9);
  // A curvy path is not degenerate.
  EXPECT_FALSE(eval::align_trajectory(random_walk(30, 5), random_walk(30, 5), AlignMode::SE3).degenerate_positions);
}

TEST(Alignment, ModeNamesParse) {
  EXPECT_EQ(eval::parse_align_mode("sim3"), AlignMode::Sim3);
  EXPECT_THROW(eval::parse_align_mode("se2"), ConfigError);
}

}  // namespace
}  // namespace lvo::test
