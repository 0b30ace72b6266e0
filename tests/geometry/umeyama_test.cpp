// Closed-form rigid fit (Umeyama/Kabsch), its reflection fix and the degeneracy checks.
#include <gtest/gtest.h>

#include <random>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "lvo/geometry/umeyama.hpp"
#include "synthetic_pairs.hpp"

namespace {

using lvo::geometry::DegeneracyLimits;
using lvo::geometry::fit_umeyama;
using lvo::geometry::IndexSpan;
using lvo::geometry::RigidMotion;
using lvo::test::PairSet;

TEST(Umeyama, ExactCorrespondencesRecoverRandomMotionTo1e9) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const RigidMotion truth = lvo::test::random_motion(rng, 3.1, 20.0);  // up to ~178 degrees
    const PairSet s = lvo::test::make_scene_pairs(rng, truth, 40, 0.0, 0.0);
    const auto idx = lvo::test::all_indices(s.size());
    const auto fit = fit_umeyama(s.view(), idx, true);
    EXPECT_LT(lvo::test::rotation_error_rad(fit.T_prev_cur, truth), 1e-9) << "trial " << trial;
    EXPECT_LT(lvo::test::translation_error_m(fit.T_prev_cur, truth), 1e-9) << "trial " << trial;
    EXPECT_EQ(fit.num_used, s.size());
    EXPECT_FALSE(lvo::geometry::degeneracy_reason(fit, DegeneracyLimits{}).has_value());
    EXPECT_LT(lvo::geometry::rmse_m(s.view(), idx, fit.T_prev_cur), 1e-9);
  }
}

TEST(Umeyama, UsesOnlyTheIndexedSubset) {
  std::mt19937_64 rng(8);
  const RigidMotion truth = lvo::test::random_motion(rng, 1.0, 5.0);
  PairSet s = lvo::test::make_scene_pairs(rng, truth, 30, 0.0, 0.0);
  // Corrupt pairs 0..9 and fit on 10..29 only.
  for (int i = 0; i < 10; ++i) s.p_prev_m[i] += Eigen::Vector3d(5.0, -3.0, 1.0);
  std::vector<uint32_t> idx;
  for (uint32_t i = 10; i < 30; ++i) idx.push_back(i);
  const auto fit = fit_umeyama(s.view(), idx, true);
  EXPECT_EQ(fit.num_used, 20u);
  EXPECT_LT(lvo::test::rotation_error_rad(fit.T_prev_cur, truth), 1e-9);
  EXPECT_LT(lvo::test::translation_error_m(fit.T_prev_cur, truth), 1e-9);
}

TEST(Umeyama, ZeroWeightsRemovePairsAndWeightsCountLikeRepetition) {
  std::mt19937_64 rng(9);
  const RigidMotion motion_a = lvo::test::random_motion(rng, 0.5, 2.0);
  const RigidMotion motion_b = lvo::test::random_motion(rng, 0.5, 2.0);
  PairSet s = lvo::test::make_scene_pairs(rng, motion_a, 20, 0.0, 0.0);
  const PairSet b = lvo::test::make_scene_pairs(rng, motion_b, 20, 0.0, 0.0);
  for (std::size_t i = 0; i < b.size(); ++i) s.add(b.p_prev_m[i], b.p_cur_m[i], 0.0);
  const auto idx = lvo::test::all_indices(s.size());

  const auto weighted = fit_umeyama(s.view(), idx, /*use_weights=*/true);
  EXPECT_EQ(weighted.num_used, 20u);
  EXPECT_LT(lvo::test::rotation_error_rad(weighted.T_prev_cur, motion_a), 1e-9);
  EXPECT_LT(lvo::test::translation_error_m(weighted.T_prev_cur, motion_a), 1e-9);
  // Ignoring the weights mixes both motions: far from either.
  const auto unweighted = fit_umeyama(s.view(), idx, /*use_weights=*/false);
  EXPECT_EQ(unweighted.num_used, 40u);
  EXPECT_GT(lvo::test::translation_error_m(unweighted.T_prev_cur, motion_a), 1e-3);

  // Noisy pairs with integer weights give the same fit as the pairs repeated that often.
  PairSet noisy = lvo::test::make_scene_pairs(rng, motion_a, 25, 0.05, 0.0);
  PairSet repeated;
  for (std::size_t i = 0; i < noisy.size(); ++i) {
    const int copies = 1 + static_cast<int>(i % 3);
    noisy.weight[i] = copies;
    for (int c = 0; c < copies; ++c) repeated.add(noisy.p_prev_m[i], noisy.p_cur_m[i]);
  }
  const auto w_fit = fit_umeyama(noisy.view(), lvo::test::all_indices(noisy.size()), true);
  const auto r_fit = fit_umeyama(repeated.view(), lvo::test::all_indices(repeated.size()), true);
  EXPECT_LT(lvo::test::rotation_error_rad(w_fit.T_prev_cur, r_fit.T_prev_cur), 1e-12);
  EXPECT_LT(lvo::test::translation_error_m(w_fit.T_prev_cur, r_fit.T_prev_cur), 1e-11);
  EXPECT_DOUBLE_EQ(w_fit.weight_sum, static_cast<double>(repeated.size()));
}

TEST(Umeyama, NearlyPlanarNoisyDataNeverYieldsAReflection) {
  // Points on a plane with tiny out-of-plane noise: det(Sigma) takes either sign, so plain
  // Kabsch R = U V^T returns a reflection in about half of the trials. The det(U)det(V) fix
  // must return the true rotation every time.
  std::mt19937_64 rng(10);
  std::uniform_real_distribution<double> in_plane(-10.0, 10.0);
  std::normal_distribution<double> off_plane(0.0, 1e-7);
  int naive_reflections = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const RigidMotion truth = lvo::test::random_motion(rng, 3.0, 5.0);
    PairSet s;
    for (int i = 0; i < 12; ++i) {
      // Independent off-plane offsets at both ends: the normal-normal entry of Sigma is
      // sum(a_i b_i), of random sign.
      const Eigen::Vector3d on_plane(in_plane(rng), in_plane(rng), -1.8);
      const Eigen::Vector3d p_cur = on_plane + Eigen::Vector3d(0, 0, off_plane(rng));
      s.add(truth.apply(on_plane + Eigen::Vector3d(0, 0, off_plane(rng))), p_cur);
    }
    const auto idx = lvo::test::all_indices(s.size());
    const auto m = lvo::geometry::compute_pair_moments(s.view(), idx, false);
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m.cross_covariance_m2, Eigen::ComputeFullU | Eigen::ComputeFullV);
    if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) ++naive_reflections;

    const auto fit = fit_umeyama(s.view(), idx, false);
    EXPECT_NEAR(fit.T_prev_cur.R_prev_cur.determinant(), 1.0, 1e-12);
    EXPECT_LT(lvo::test::rotation_error_rad(fit.T_prev_cur, truth), 1e-6) << "trial " << trial;
  }
  EXPECT_GT(naive_reflections, 0) << "the data never exercised the reflection case";
}

TEST(Umeyama, MirroredPointsGiveTheBestProperRotation) {
  // p_prev = mirror(p_cur): no rotation fits; the answer must still be a rotation, and the best
  // one: no random or nearby rotation may have a lower cost.
  std::mt19937_64 rng(11);
  PairSet s;
  for (int i = 0; i < 30; ++i) {
    const Eigen::Vector3d p = lvo::test::random_scene_point(rng, 10.0);
    s.add(Eigen::Vector3d(p.x(), p.y(), -p.z()), p);
  }
  const auto idx = lvo::test::all_indices(s.size());
  const auto fit = fit_umeyama(s.view(), idx, false);
  const Eigen::Matrix3d& R = fit.T_prev_cur.R_prev_cur;
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  const double best_cost = lvo::geometry::rmse_m(s.view(), idx, fit.T_prev_cur);
  for (int k = 0; k < 500; ++k) {
    // The optimal t for a given R is mu_prev - R mu_cur; compare at that t.
    const RigidMotion random_rotation = lvo::test::random_motion(rng, k < 250 ? 0.05 : 3.14, 0.0);
    RigidMotion other;
    other.R_prev_cur = random_rotation.R_prev_cur * R;
    const auto moments = lvo::geometry::compute_pair_moments(s.view(), idx, false);
    other.t_prev_cur = moments.centroid_prev_m - other.R_prev_cur * moments.centroid_cur_m;
    EXPECT_GE(lvo::geometry::rmse_m(s.view(), idx, other), best_cost - 1e-12);
  }
}

TEST(Umeyama, CollinearPointsAreDegenerate) {
  PairSet s;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d p = Eigen::Vector3d(1.0, 2.0, 0.5) + i * Eigen::Vector3d(0.3, -0.2, 0.1);
    s.add(p + Eigen::Vector3d(1, 0, 0), p);
  }
  const auto fit = fit_umeyama(s.view(), lvo::test::all_indices(s.size()), true);
  EXPECT_LT(fit.spread.shape_condition, 1e-12);
  const auto reason = lvo::geometry::degeneracy_reason(fit, DegeneracyLimits{});
  ASSERT_TRUE(reason.has_value());
  EXPECT_NE(reason->find("collinear"), std::string::npos) << *reason;
}

TEST(Umeyama, NearlyCollinearPointsAreDegenerateAtTheDefaultLimit) {
  // A 20 m kerb with 2 cm of sideways scatter: rotation about the kerb is unobservable.
  std::mt19937_64 rng(12);
  std::normal_distribution<double> side(0.0, 0.02);
  PairSet s;
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector3d p(5.0 + 0.5 * i, 3.0 + side(rng), -1.8 + side(rng));
    s.add(p, p);
  }
  const auto fit = fit_umeyama(s.view(), lvo::test::all_indices(s.size()), true);
  EXPECT_GT(fit.spread.shape_condition, 0.0);
  EXPECT_LT(fit.spread.shape_condition, DegeneracyLimits{}.min_shape_condition);
  EXPECT_TRUE(lvo::geometry::degeneracy_reason(fit, DegeneracyLimits{}).has_value());
}

TEST(Umeyama, SmallFarCoplanarPatchIsDegenerateButAWidePlaneIsNot) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const RigidMotion truth = lvo::test::random_motion(rng, 0.2, 1.0);
  DegeneracyLimits limits;
  limits.min_relative_spread = 0.02;  // the umeyama plugin's default

  // A 1 m x 1 m patch of a wall 60 m away: lever arm ~0.4 m at 60 m.
  PairSet far_patch;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d p(60.0, 0.5 * unit(rng), 0.5 * unit(rng));
    far_patch.add(truth.apply(p), p);
  }
  const auto far_fit = fit_umeyama(far_patch.view(), lvo::test::all_indices(far_patch.size()), true);
  EXPECT_GT(far_fit.spread.shape_condition, 0.1);  // its shape is fine ...
  EXPECT_LT(far_fit.spread.relative_spread(), 0.02);  // ... it is just too small for its distance
  const auto reason = lvo::geometry::degeneracy_reason(far_fit, limits);
  ASSERT_TRUE(reason.has_value());
  EXPECT_NE(reason->find("too small for its distance"), std::string::npos) << *reason;

  // The ground around the sensor is coplanar too, yet it fixes all six degrees of freedom.
  PairSet ground;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d p(20.0 * unit(rng), 20.0 * unit(rng), -1.8);
    ground.add(truth.apply(p), p);
  }
  const auto ground_fit = fit_umeyama(ground.view(), lvo::test::all_indices(ground.size()), true);
  EXPECT_FALSE(lvo::geometry::degeneracy_reason(ground_fit, limits).has_value());
  EXPECT_LT(lvo::test::rotation_error_rad(ground_fit.T_prev_cur, truth), 1e-9);
  EXPECT_LT(lvo::test::translation_error_m(ground_fit.T_prev_cur, truth), 1e-9);
}

TEST(Umeyama, TooFewCorrespondencesAreReported) {
  std::mt19937_64 rng(14);
  const PairSet s = lvo::test::make_scene_pairs(rng, RigidMotion{}, 5, 0.0, 0.0);
  const std::vector<uint32_t> two{0, 1};
  const auto fit2 = fit_umeyama(s.view(), two, true);
  const auto reason2 = lvo::geometry::degeneracy_reason(fit2, DegeneracyLimits{});
  ASSERT_TRUE(reason2.has_value());
  EXPECT_NE(reason2->find("2 usable"), std::string::npos) << *reason2;

  const auto fit0 = fit_umeyama(s.view(), IndexSpan{}, true);
  EXPECT_EQ(fit0.num_used, 0u);
  EXPECT_TRUE(lvo::geometry::degeneracy_reason(fit0, DegeneracyLimits{}).has_value());

  DegeneracyLimits need_six;
  need_six.min_correspondences = 6;
  const auto fit5 = fit_umeyama(s.view(), lvo::test::all_indices(5), true);
  EXPECT_TRUE(lvo::geometry::degeneracy_reason(fit5, need_six).has_value());
  need_six.min_correspondences = 5;
  EXPECT_FALSE(lvo::geometry::degeneracy_reason(fit5, need_six).has_value());
}

TEST(PointSpread, ConditionOfKnownShapes) {
  using lvo::geometry::assess_spread;
  // Isotropic: all rotation axes equally observed.
  EXPECT_DOUBLE_EQ(assess_spread(Eigen::Matrix3d::Identity(), 3.0).shape_condition, 1.0);
  // Planar square (l = 0, 1, 1): (0 + 1) / (1 + 1).
  const auto planar = assess_spread(Eigen::Vector3d(1.0, 1.0, 0.0).asDiagonal(), 2.0);
  EXPECT_NEAR(planar.shape_condition, 0.5, 1e-15);
  EXPECT_NEAR(planar.lever_arm_m, 1.0, 1e-15);
  // Line: nothing constrains the rotation about it.
  const auto line = assess_spread(Eigen::Vector3d(4.0, 0.0, 0.0).asDiagonal(), 4.0);
  EXPECT_EQ(line.shape_condition, 0.0);
  EXPECT_EQ(line.lever_arm_m, 0.0);
  // Lever arm / RMS range.
  const auto s = assess_spread(Eigen::Vector3d(0.0, 0.25, 0.25).asDiagonal(), 100.0);
  EXPECT_NEAR(s.lever_arm_m, 0.5, 1e-15);
  EXPECT_NEAR(s.relative_spread(), 0.05, 1e-15);
}

}  // namespace
