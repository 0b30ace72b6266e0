// 3-point rigid RANSAC: recovery under outliers, determinism, adaptive sample count, failures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "lvo/geometry/ransac.hpp"
#include "synthetic_pairs.hpp"

namespace {

using lvo::geometry::RansacOptions;
using lvo::geometry::RansacResult;
using lvo::geometry::RansacStatus;
using lvo::geometry::RigidMotion;
using lvo::geometry::RigidRansac;
using lvo::test::PairSet;

std::vector<uint32_t> true_inliers(const PairSet& s) {
  std::vector<uint32_t> idx;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (!s.is_outlier[i]) idx.push_back(static_cast<uint32_t>(i));
  return idx;
}

class RansacOutlierFraction : public ::testing::TestWithParam<double> {};

TEST_P(RansacOutlierFraction, RecoversTheMotionAndFlagsExactlyTheOutliers) {
  const double outlier_fraction = GetParam();
  std::mt19937_64 rng(100 + static_cast<uint64_t>(100 * outlier_fraction));
  const RigidMotion truth = lvo::test::random_motion(rng, 0.3, 2.0);  // scan-to-scan sized
  const PairSet s = lvo::test::make_scene_pairs(rng, truth, 500, 0.02, outlier_fraction);

  RigidRansac ransac(RansacOptions{});
  RansacResult result;
  ransac.estimate(s.view(), std::nullopt, result);
  ASSERT_EQ(result.status, RansacStatus::ok) << result.message;
  // 0.02 m per-axis noise on >= 100 inliers spread over 60 m.
  EXPECT_LT(lvo::test::rotation_error_rad(result.T_prev_cur, truth), 1e-3);
  EXPECT_LT(lvo::test::translation_error_m(result.T_prev_cur, truth), 0.02);
  EXPECT_EQ(result.inliers, true_inliers(s));
  EXPECT_TRUE(std::is_sorted(result.inliers.begin(), result.inliers.end()));
  EXPECT_LE(result.iterations, RansacOptions{}.max_iterations);
  EXPECT_EQ(result.usable, s.size());
}

INSTANTIATE_TEST_SUITE_P(Fractions, RansacOutlierFraction, ::testing::Values(0.3, 0.6, 0.8),
                         [](const ::testing::TestParamInfo<double>& info) {
                           return "outliers_" + std::to_string(std::lround(100 * info.param)) + "pct";
                         });

TEST(Ransac, SameSeedSameResultRegardlessOfHistory) {
  std::mt19937_64 rng(200);
  const RigidMotion truth = lvo::test::random_motion(rng, 0.3, 2.0);
  const PairSet s = lvo::test::make_scene_pairs(rng, truth, 300, 0.02, 0.6);
  const PairSet other = lvo::test::make_scene_pairs(rng, truth, 100, 0.02, 0.2);
  RansacOptions options;
  options.seed = 1234;

  RigidRansac a(options), b(options);
  RansacResult ra, rb, scratch;
  a.estimate(s.view(), std::nullopt, ra);
  b.estimate(other.view(), std::nullopt, scratch);  // b has history, a does not
  b.estimate(s.view(), std::nullopt, rb);
  ASSERT_EQ(ra.status, RansacStatus::ok);
  EXPECT_EQ(ra.inliers, rb.inliers);
  EXPECT_EQ(ra.iterations, rb.iterations);
  EXPECT_EQ(ra.best_iteration, rb.best_iteration);
  EXPECT_EQ(ra.T_prev_cur.matrix(), rb.T_prev_cur.matrix());  // bitwise

  // Another seed draws other samples, so the winning sample comes at another position (fixed
  // data and seeds: deterministic too), but the consensus is the same.
  options.seed = 99;
  RigidRansac c(options);
  RansacResult rc;
  c.estimate(s.view(), std::nullopt, rc);
  ASSERT_EQ(rc.status, RansacStatus::ok);
  EXPECT_NE(rc.best_iteration, ra.best_iteration);
  EXPECT_EQ(rc.inliers, ra.inliers);
}

TEST(Ransac, RequiredIterationsFollowsTheFormula) {
  using lvo::geometry::required_iterations;
  // log(1 - 0.99) / log(1 - 0.5^3) = 34.5
  EXPECT_EQ(required_iterations(0.5, 0.99, 1000), 35u);
  // 80% outliers at 0.999: log(0.001) / log(1 - 0.008) = 860.0
  EXPECT_EQ(required_iterations(0.2, 0.999, 5000), 861u);
  EXPECT_EQ(required_iterations(0.2, 0.999, 500), 500u);
  EXPECT_EQ(required_iterations(1.0, 0.999, 500), 1u);
  EXPECT_EQ(required_iterations(0.0, 0.999, 500), 500u);
  EXPECT_EQ(required_iterations(1e-4, 0.999, 7), 7u);  // w^3 = 1e-12 must not round to "never"
}

TEST(Ransac, AdaptiveIterationsFallAsTheInlierRatioRises) {
  std::mt19937_64 rng(300);
  const RigidMotion truth = lvo::test::random_motion(rng, 0.3, 2.0);
  std::vector<uint32_t> iterations;
  for (double outlier_fraction : {0.1, 0.4, 0.7}) {
    const PairSet s = lvo::test::make_scene_pairs(rng, truth, 400, 0.02, outlier_fraction);
    RigidRansac ransac(RansacOptions{});
    RansacResult r;
    ransac.estimate(s.view(), std::nullopt, r);
    ASSERT_EQ(r.status, RansacStatus::ok) << r.message;
    // The loop stopped by the formula for the ratio it had found (up to the noise at the
    // threshold border), far below the cap.
    const double w = static_cast<double>(r.inliers.size()) / s.size();
    EXPECT_LE(r.iterations, lvo::geometry::required_iterations(w * 0.9, 0.999, 2000));
    iterations.push_back(r.iterations);
  }
  EXPECT_LT(iterations[0], iterations[1]);
  EXPECT_LT(iterations[1], iterations[2]);
  EXPECT_LT(iterations[0], 20u);  // 90% inliers: ~9 samples at 0.999
}

TEST(Ransac, CorrectMotionHintRescuesATooSmallSampleBudget) {
  // 70% outliers: an all-inlier 3-sample has probability 0.027, so 3 samples almost surely
  // miss. The hint (e.g. constant velocity) is scored first and carries the estimate.
  std::mt19937_64 rng(400);
  const RigidMotion truth = lvo::test::random_motion(rng, 0.3, 2.0);
  const PairSet s = lvo::test::make_scene_pairs(rng, truth, 400, 0.02, 0.7);
  RansacOptions options;
  options.max_iterations = 3;
  RigidRansac ransac(options);
  RansacResult without, with;
  ransac.estimate(s.view(), std::nullopt, without);
  ransac.estimate(s.view(), truth, with);
  EXPECT_NE(without.inliers, true_inliers(s)) << "this seed drew a lucky sample; the test shows nothing";
  ASSERT_EQ(with.status, RansacStatus::ok) << with.message;
  EXPECT_TRUE(with.hint_was_best);
  EXPECT_EQ(with.inliers, true_inliers(s));
}

TEST(Ransac, HintNeverCostsSamplesAndAWrongHintIsHarmless) {
  std::mt19937_64 rng(401);
  const RigidMotion truth = lvo::test::random_motion(rng, 0.3, 2.0);
  const PairSet s = lvo::test::make_scene_pairs(rng, truth, 400, 0.02, 0.7);
  RigidRansac ransac(RansacOptions{});
  RansacResult without, with, with_wrong;
  ransac.estimate(s.view(), std::nullopt, without);
  ransac.estimate(s.view(), truth, with);
  ASSERT_EQ(without.status, RansacStatus::ok);
  ASSERT_EQ(with.status, RansacStatus::ok);
  // With a good hint the adaptive bound is low from the first sample on.
  EXPECT_LE(with.iterations, without.iterations);
  EXPECT_EQ(with.inliers, without.inliers);

  RigidMotion wrong = truth;
  wrong.t_prev_cur += Eigen::Vector3d(3.0, 0.0, 0.0);
  ransac.estimate(s.view(), wrong, with_wrong);
  ASSERT_EQ(with_wrong.status, RansacStatus::ok);
  EXPECT_FALSE(with_wrong.hint_was_best);
  EXPECT_EQ(with_wrong.inliers, true_inliers(s));
}

TEST(Ransac, ThresholdGrowsWithRange) {
  // One pair 100 m away, 0.5 m off: outlier at a fixed 0.1 m, inlier at 0.1 m + 1% of range.
  std::mt19937_64 rng(500);
  PairSet s = lvo::test::make_scene_pairs(rng, RigidMotion{}, 50, 0.0, 0.0);
  s.add(Eigen::Vector3d(100.5, 0.0, 0.0), Eigen::Vector3d(100.0, 0.0, 0.0));
  RansacOptions fixed;
  fixed.inlier_threshold_range_fraction = 0.0;
  RansacOptions scaled;
  scaled.inlier_threshold_range_fraction = 0.01;
  RansacResult r_fixed, r_scaled;
  RigidRansac(fixed).estimate(s.view(), std::nullopt, r_fixed);
  RigidRansac(scaled).estimate(s.view(), std::nullopt, r_scaled);
  ASSERT_EQ(r_fixed.status, RansacStatus::ok);
  ASSERT_EQ(r_scaled.status, RansacStatus::ok);
  EXPECT_EQ(r_fixed.inliers.size(), 50u);
  EXPECT_EQ(r_scaled.inliers.size(), 51u);
  EXPECT_EQ(r_scaled.inliers.back(), 50u);
}

TEST(Ransac, FewerThanThreeUsableCorrespondencesAreInsufficient) {
  PairSet s;
  s.add({1, 2, 3}, {1, 2, 3});
  s.add({4, 5, 6}, {4, 5, 6});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  s.add({nan, 0, 0}, {7, 8, 9});
  s.add({1, 1, 1}, {0, std::numeric_limits<double>::infinity(), 0});
  RansacResult r;
  RigidRansac(RansacOptions{}).estimate(s.view(), std::nullopt, r);
  EXPECT_EQ(r.status, RansacStatus::too_few_usable);
  EXPECT_EQ(r.usable, 2u);
  EXPECT_NE(r.message.find("2 usable correspondences (4 given, 2 non-finite)"), std::string::npos) << r.message;
  EXPECT_TRUE(r.inliers.empty());
}

TEST(Ransac, NoConsensusIsReportedWithTheNumbers) {
  std::mt19937_64 rng(600);
  const PairSet s = lvo::test::make_scene_pairs(rng, RigidMotion{}, 60, 0.0, 1.0);  // all outliers
  RansacOptions options;
  options.min_inliers = 8;
  RansacResult r;
  RigidRansac(options).estimate(s.view(), std::nullopt, r);
  EXPECT_EQ(r.status, RansacStatus::no_consensus);
  EXPECT_NE(r.message.find("of 60 usable correspondences is below min_inliers=8"), std::string::npos) << r.message;
  EXPECT_EQ(r.iterations, options.max_iterations);
  EXPECT_TRUE(r.inliers.empty());
}

TEST(Ransac, CollinearDataYieldsNoModel) {
  // Every 3-sample is collinear: no hypothesis may be formed at all.
  PairSet s;
  for (int i = 0; i < 30; ++i) {
    const Eigen::Vector3d p = Eigen::Vector3d(2, 1, 0) + i * Eigen::Vector3d(0.5, 0.1, 0.0);
    s.add(p, p);
  }
  RansacResult r;
  RigidRansac(RansacOptions{}).estimate(s.view(), std::nullopt, r);
  EXPECT_EQ(r.status, RansacStatus::no_consensus);
  EXPECT_NE(r.message.find("best consensus 0 of 30"), std::string::npos) << r.message;
}

}  // namespace
