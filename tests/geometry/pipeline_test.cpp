// End to end on the geometry side: ray-cast scans of a room from two poses, 2D matches with
// injected outliers, lift -> RANSAC -> Umeyama must recover the motion between the scans.
#include <gtest/gtest.h>

#include <random>

#include "lvo/geometry/ransac.hpp"
#include "lvo/geometry/umeyama.hpp"
#include "lvo/lift.hpp"
#include "synthetic_pairs.hpp"
#include "synthetic_room.hpp"

namespace {

using lvo::geometry::RigidMotion;

RigidMotion compose(const RigidMotion& a, const RigidMotion& b) {
  RigidMotion c;
  c.R_prev_cur = a.R_prev_cur * b.R_prev_cur;
  c.t_prev_cur = a.R_prev_cur * b.t_prev_cur + a.t_prev_cur;
  return c;
}

TEST(GeometryPipeline, LiftRansacUmeyamaRecoverTheMotionBetweenTwoScans) {
  const lvo::test::RoomScanner scanner;
  RigidMotion T_world_prev;
  T_world_prev.t_prev_cur = Eigen::Vector3d(0.5, -0.3, 0.0);
  // One scan-to-scan step: 0.8 m forward, a little sideways and up, 3 degrees of yaw, some roll.
  RigidMotion T_prev_cur;
  T_prev_cur.R_prev_cur = (Eigen::AngleAxisd(0.052, Eigen::Vector3d::UnitZ()) *
                           Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitX())).toRotationMatrix();
  T_prev_cur.t_prev_cur = Eigen::Vector3d(0.8, 0.1, 0.02);
  const lvo::LidarScan prev = scanner.scan(T_world_prev);
  const lvo::LidarScan cur = scanner.scan(compose(T_world_prev, T_prev_cur));

  // True matches: pixel centres of cur, re-projected into prev through the true motion.
  std::mt19937_64 rng(900);
  std::uniform_int_distribution<int> any_row(0, scanner.height - 1), any_col(0, scanner.width - 1);
  std::vector<lvo_correspondence_2d> matches;
  std::vector<bool> is_outlier;
  for (int k = 0; k < 700; ++k) {
    const int row = any_row(rng), col = any_col(rng);
    const Eigen::Vector3d p_cur = lvo::test::scan_xyz_of(cur, row, col);
    const auto uv_prev = scanner.project(T_prev_cur.apply(p_cur));
    if (!uv_prev) continue;
    matches.push_back({static_cast<float>((*uv_prev)[0]), static_cast<float>((*uv_prev)[1]), col + 0.5f, row + 0.5f, 1.0f});
    is_outlier.push_back(false);
  }
  // 40% wrong matches: random pixel pairs.
  const std::size_t n_true = matches.size();
  for (std::size_t k = 0; k < n_true * 2 / 3; ++k) {
    matches.push_back({any_col(rng) + 0.5f, any_row(rng) + 0.5f, any_col(rng) + 0.5f, any_row(rng) + 0.5f, 1.0f});
    is_outlier.push_back(true);
  }

  std::vector<lvo_correspondence_3d> lifted;
  lvo::LiftStats stats;
  lvo::LiftOptions lift_options;
  lvo::lift_correspondences(prev, cur, matches.data(), matches.size(), lift_options, lifted, &stats);
  EXPECT_EQ(stats.input, matches.size());
  // A convex room has no depth edges, every ray has a return: everything lifts, so lifted[i]
  // is matches[i].
  ASSERT_EQ(stats.lifted, matches.size());

  lvo::test::PairSet pairs;
  for (const lvo_correspondence_3d& c : lifted)
    pairs.add({c.p_prev[0], c.p_prev[1], c.p_prev[2]}, {c.p_cur[0], c.p_cur[1], c.p_cur[2]}, c.weight);
  lvo::geometry::RigidRansac ransac(lvo::geometry::RansacOptions{});
  lvo::geometry::RansacResult inliers;
  ransac.estimate(pairs.view(), std::nullopt, inliers);
  ASSERT_EQ(inliers.status, lvo::geometry::RansacStatus::ok) << inliers.message;
  std::vector<uint32_t> true_inliers;
  for (std::size_t i = 0; i < is_outlier.size(); ++i)
    if (!is_outlier[i]) true_inliers.push_back(static_cast<uint32_t>(i));
  EXPECT_EQ(inliers.inliers, true_inliers);

  const auto fit = lvo::geometry::fit_umeyama(pairs.view(), inliers.inliers, /*use_weights=*/true);
  lvo::geometry::DegeneracyLimits limits;
  limits.min_relative_spread = 0.02;
  EXPECT_FALSE(lvo::geometry::degeneracy_reason(fit, limits).has_value());
  // Residual error comes from float xyz and from bilinear interpolation between rays on the
  // walls (0.35 deg columns, 0.5 deg rows).
  EXPECT_LT(lvo::test::rotation_error_rad(fit.T_prev_cur, T_prev_cur), 5e-5);  // measured 5e-6
  EXPECT_LT(lvo::test::translation_error_m(fit.T_prev_cur, T_prev_cur), 2e-3);  // measured 0.2 mm
}

}  // namespace
