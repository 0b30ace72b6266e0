// Robust Levenberg-Marquardt refinement of point-to-point residuals.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include <Eigen/LU>

#include "lvo/geometry/robust_refine.hpp"
#include "lvo/geometry/umeyama.hpp"
#include "synthetic_pairs.hpp"

namespace {

using lvo::geometry::RefineOptions;
using lvo::geometry::RefineReport;
using lvo::geometry::RigidMotion;
using lvo::geometry::RobustKernel;
using lvo::test::PairSet;

/// 200 inliers with 2 cm noise plus 12 outliers displaced 1-2 m in one direction: they drag the
/// least-squares fit but each sits far beyond the kernel scale.
PairSet noisy_pairs_with_biased_outliers(std::mt19937_64& rng, const RigidMotion& truth) {
  PairSet s = lvo::test::make_scene_pairs(rng, truth, 200, 0.02, 0.0);
  std::uniform_real_distribution<double> offset(1.0, 2.0);
  for (int i = 0; i < 12; ++i) {
    const Eigen::Vector3d p_cur = lvo::test::random_scene_point(rng, 10.0);
    s.add(truth.apply(p_cur) + Eigen::Vector3d(offset(rng), 0.5 * offset(rng), 0.0), p_cur, 1.0, true);
  }
  return s;
}

class RobustRefineKernel : public ::testing::TestWithParam<RobustKernel> {};

TEST_P(RobustRefineKernel, ReducesTheErrorOfTheClosedFormUnderOutliers) {
  std::mt19937_64 rng(700);
  const RigidMotion truth = lvo::test::random_motion(rng, 0.3, 2.0);
  const PairSet s = noisy_pairs_with_biased_outliers(rng, truth);
  const auto idx = lvo::test::all_indices(s.size());
  const auto closed_form = lvo::geometry::fit_umeyama(s.view(), idx, true);

  RefineOptions options;
  options.kernel = GetParam();
  options.kernel_scale_m = 0.05;
  options.max_iterations = 30;
  RefineReport report;
  const RigidMotion refined =
      lvo::geometry::refine_levenberg_marquardt(s.view(), idx, closed_form.T_prev_cur, options, &report);

  const double t_err_before = lvo::test::translation_error_m(closed_form.T_prev_cur, truth);
  const double t_err_after = lvo::test::translation_error_m(refined, truth);
  const double r_err_before = lvo::test::rotation_error_rad(closed_form.T_prev_cur, truth);
  const double r_err_after = lvo::test::rotation_error_rad(refined, truth);
  EXPECT_GT(t_err_before, 0.05) << "the outliers should bias the least-squares fit";
  EXPECT_LT(t_err_after, 0.25 * t_err_before);
  EXPECT_LT(t_err_after, 0.01);
  EXPECT_LT(r_err_after, r_err_before);
  EXPECT_LT(report.final_cost, report.initial_cost);
  EXPECT_GT(report.iterations, 0);
  EXPECT_NEAR(refined.R_prev_cur.determinant(), 1.0, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Kernels, RobustRefineKernel, ::testing::Values(RobustKernel::huber, RobustKernel::cauchy),
                         [](const ::testing::TestParamInfo<RobustKernel>& info) {
                           return std::string(info.param == RobustKernel::huber ? "huber" : "cauchy");
                         });

TEST(RobustRefine, WithoutKernelConvergesToTheClosedFormFromAPerturbedStart) {
  // Gauss-Newton on the plain L2 cost must land on Umeyama's global optimum: checks the
  // Jacobian and the retraction together.
  std::mt19937_64 rng(701);
  const RigidMotion truth = lvo::test::random_motion(rng, 0.5, 3.0);
  const PairSet s = lvo::test::make_scene_pairs(rng, truth, 100, 0.05, 0.0);
  const auto idx = lvo::test::all_indices(s.size());
  const auto closed_form = lvo::geometry::fit_umeyama(s.view(), idx, true);

  RigidMotion start = closed_form.T_prev_cur;
  start.R_prev_cur = lvo::test::random_motion(rng, 0.2, 0.0).R_prev_cur * start.R_prev_cur;
  start.t_prev_cur += Eigen::Vector3d(0.5, -0.4, 0.3);
  RefineOptions options;
  options.kernel = RobustKernel::none;
  options.max_iterations = 50;
  RefineReport report;
  const RigidMotion refined = lvo::geometry::refine_levenberg_marquardt(s.view(), idx, start, options, &report);
  EXPECT_TRUE(report.converged);
  EXPECT_LT(lvo::test::rotation_error_rad(refined, closed_form.T_prev_cur), 1e-9);
  EXPECT_LT(lvo::test::translation_error_m(refined, closed_form.T_prev_cur), 1e-8);

  // And from the optimum itself it does not move.
  const RigidMotion stay =
      lvo::geometry::refine_levenberg_marquardt(s.view(), idx, closed_form.T_prev_cur, options, &report);
  EXPECT_LT(lvo::test::translation_error_m(stay, closed_form.T_prev_cur), 1e-10);
}

TEST(RobustRefine, ZeroIterationsReturnsTheStart) {
  std::mt19937_64 rng(702);
  const PairSet s = lvo::test::make_scene_pairs(rng, RigidMotion{}, 20, 0.05, 0.0);
  RigidMotion start;
  start.t_prev_cur = Eigen::Vector3d(1, 2, 3);
  RefineOptions options;
  options.max_iterations = 0;
  const RigidMotion out =
      lvo::geometry::refine_levenberg_marquardt(s.view(), lvo::test::all_indices(s.size()), start, options);
  EXPECT_EQ(out.matrix(), start.matrix());
}

TEST(RobustRefine, KernelsAreContinuousAndMatchTheirIrlsWeights) {
  using lvo::geometry::irls_weight;
  using lvo::geometry::robust_cost;
  const double k = 0.1;
  for (const RobustKernel kernel : {RobustKernel::none, RobustKernel::huber, RobustKernel::cauchy}) {
    for (const double s : {0.0, 0.02, 0.0999, 0.1, 0.1001, 0.5, 3.0}) {
      // w(s) = rho'(s) / s, checked by central differences.
      if (s > 0.0) {
        const double h = 1e-7;
        const double derivative = (robust_cost(kernel, k, s + h) - robust_cost(kernel, k, s - h)) / (2 * h);
        EXPECT_NEAR(irls_weight(kernel, k, s), derivative / s, 1e-5) << "s=" << s;
      }
      EXPECT_LE(robust_cost(kernel, k, s), 0.5 * s * s + 1e-15);  // never above quadratic
    }
  }
  EXPECT_DOUBLE_EQ(robust_cost(RobustKernel::huber, k, 1.0), k * 1.0 - 0.5 * k * k);
  EXPECT_DOUBLE_EQ(irls_weight(RobustKernel::cauchy, k, k), 0.5);
  EXPECT_EQ(lvo::geometry::robust_kernel_from_string("cauchy"), RobustKernel::cauchy);
  EXPECT_FALSE(lvo::geometry::robust_kernel_from_string("tukey").has_value());
}

}  // namespace
