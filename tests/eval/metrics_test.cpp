// Metric correctness on hand-made trajectories whose answers are known in closed form.
#include <cmath>

#include <gtest/gtest.h>

#include "lvo/errors.hpp"
#include "lvo/eval/evaluation.hpp"
#include "lvo/eval/metrics.hpp"
#include "synthetic_trajectories.hpp"

namespace lvo::test {
namespace {

constexpr double kTight = 1e-9;

/// A curvy GT with rotations about every axis, so offsets are tested on more than a line.
std::vector<Eigen::Matrix4d> curvy_gt(size_t n) {
  std::vector<Eigen::Matrix4d> steps;
  for (size_t i = 0; i + 1 < n; ++i) {
    const double s = static_cast<double>(i);
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.02 * std::sin(0.1 * s), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.01 * std::cos(0.07 * s), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitX())).toRotationMatrix();
    steps.push_back(pose(R, Eigen::Vector3d(1.0, 0.1 * std::sin(0.05 * s), 0.02)));
  }
  return integrate(steps);
}

eval::EvalOptions options_with(eval::AlignMode align) {
  eval::EvalOptions o;
  o.align = align;
  return o;
}

TEST(Metrics, RollPitchYawIsZyx) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(deg2rad(30), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(deg2rad(20), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(deg2rad(10), Eigen::Vector3d::UnitX())).toRotationMatrix();
  const Eigen::Vector3d rpy = eval::roll_pitch_yaw_deg(R);
  EXPECT_NEAR(rpy.x(), 10.0, kTight);
  EXPECT_NEAR(rpy.y(), 20.0, kTight);
  EXPECT_NEAR(rpy.z(), 30.0, kTight);
  EXPECT_NEAR(eval::rotation_angle_deg(Eigen::AngleAxisd(deg2rad(42), Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix()),
              42.0, 1e-7);
}

TEST(Metrics, ErrorStatsArePopulationStatistics) {
  const eval::ErrorStats s = eval::compute_error_stats({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // numpy.std, divide by n
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.max, 4);
  EXPECT_DOUBLE_EQ(eval::compute_error_stats({5, 1, 3}).median, 3);
  EXPECT_TRUE(std::isnan(eval::compute_error_stats({}).rmse));
}

// A constant offset of the world frame changes no relative motion: every relative metric is
// exactly 0; unaligned ATE is the offset's length, SE(3)-aligned ATE is 0.
TEST(Metrics, PureTranslationOffset) {
  const auto gt = curvy_gt(120);
  std::vector<Eigen::Matrix4d> est;
  for (const auto& Q : gt) est.push_back(translation(3.0, -1.0, 0.5) * Q);
  const eval::Evaluation none =
      eval::evaluate(make_trajectory(gt), make_trajectory(est), options_with(eval::AlignMode::None));
  EXPECT_EQ(none.poses.size(), 120u);
  EXPECT_EQ(none.step.count(), 119u);
  for (size_t a = 0; a < 6; ++a) {
    EXPECT_NEAR(none.step.axis[a].mean, 0.0, kTight) << eval::kAxisNames[a];
    EXPECT_NEAR(none.step.axis[a].std, 0.0, kTight) << eval::kAxisNames[a];
  }
  EXPECT_NEAR(none.step.t_rmse_m, 0.0, kTight);
  EXPECT_NEAR(none.step.r_rmse_deg, 0.0, 1e-5);  // acos near 1: sqrt(eps) resolution
  EXPECT_GT(none.drift.count, 0u);
  EXPECT_NEAR(none.drift.t_pct, 0.0, kTight);
  EXPECT_NEAR(none.ape.t.rmse, std::sqrt(9.0 + 1.0 + 0.25), kTight);
  EXPECT_NEAR(none.ape.t.std, 0.0, kTight);
  const eval::Evaluation se3 = eval::evaluate(make_trajectory(gt), make_trajectory(est), options_with(eval::AlignMode::SE3));
  EXPECT_NEAR(se3.ape.t.rmse, 0.0, 1e-8);
}

// Every estimated step turns 0.1 deg more than the GT's straight 1 m steps.
TEST(Metrics, ConstantYawDrift) {
  const double delta_deg = 0.1, delta = deg2rad(delta_deg);
  const auto gt = straight_line(101, 1.0);  // 100 m
  const auto est = integrate(std::vector<Eigen::Matrix4d>(100, translation(1, 0, 0) * rotation_z(delta)));
  const eval::Evaluation e = eval::evaluate(make_trajectory(gt), make_trajectory(est), options_with(eval::AlignMode::None));

  // E_i = T(1)^-1 T(1) Rz(delta) = Rz(delta): yaw error delta on every step, nothing else.
  EXPECT_NEAR(e.step.axis[5].mean, delta_deg, kTight);
  EXPECT_NEAR(e.step.axis[5].std, 0.0, kTight);
  for (size_t a = 0; a < 5; ++a) EXPECT_NEAR(e.step.axis[a].mean, 0.0, kTight) << eval::kAxisNames[a];
  EXPECT_NEAR(e.step.r_rmse_deg, delta_deg, 1e-7);
  EXPECT_NEAR(e.step.t_rmse_m, 0.0, kTight);

  // Drift: segment of nominal L spans m = L + 1 frames (first k with dist[k] > dist[f] + L);
  // angle(E) = m delta; |t(E)| = |(m, 0) - sum_{j<m} (cos j delta, sin j delta)|.
  size_t total = 0;
  double t_sum = 0, r_sum = 0;
  for (const eval::DriftLength& d : e.drift.per_length) {
    const int m = static_cast<int>(d.length_m) + 1;
    double cx = 0, sy = 0;
    for (int j = 0; j < m; ++j) {
      cx += std::cos(j * delta);
      sy += std::sin(j * delta);
    }
    const double t_err = std::hypot(m - cx, sy) / d.length_m;
    const double r_deg_per_m = m * delta_deg / d.length_m;
    const size_t count = static_cast<size_t>((99 - static_cast<int>(d.length_m)) / 10 + 1);  // first frames 0,10,..
    EXPECT_EQ(d.count, count) << d.length_m;
    EXPECT_NEAR(d.t_pct, 100.0 * t_err, 1e-9) << d.length_m;
    EXPECT_NEAR(d.r_deg_per_m, r_deg_per_m, 1e-7) << d.length_m;
    total += count;
    t_sum += count * 100.0 * t_err;
    r_sum += count * r_deg_per_m;
  }
  EXPECT_EQ(e.drift.count, total);
  EXPECT_NEAR(e.drift.t_pct, t_sum / total, 1e-9);  // pooled over entries, as the devkit
  EXPECT_NEAR(e.drift.r_deg_per_m, r_sum / total, 1e-7);
}

// Step noise of known population std: x alternates +-0.02 m, y follows +,+,-,- of 0.01 m,
// roll alternates +-0.05 deg; 200 steps, so the means are exactly 0.
TEST(Metrics, NoiseOfKnownStd) {
  const double sx = 0.02, sy = 0.01, sr_deg = 0.05;
  std::vector<Eigen::Matrix4d> steps;
  for (int i = 0; i < 200; ++i) {
    const double nx = (i % 2 ? -sx : sx), ny = (i % 4 < 2 ? sy : -sy), nr = (i % 2 ? -1 : 1) * deg2rad(sr_deg);
    Eigen::Matrix4d roll = Eigen::Matrix4d::Identity();
    roll.topLeftCorner<3, 3>() = Eigen::AngleAxisd(nr, Eigen::Vector3d::UnitX()).toRotationMatrix();
    steps.push_back(translation(1.0 + nx, ny, 0) * roll);
  }
  const auto gt = straight_line(201, 1.0);
  const eval::Evaluation e =
      eval::evaluate(make_trajectory(gt), make_trajectory(integrate(steps)), options_with(eval::AlignMode::None));
  const double expected_mean[6] = {0, 0, 0, 0, 0, 0}, expected_std[6] = {sx, sy, 0, sr_deg, 0, 0};
  for (size_t a = 0; a < 6; ++a) {
    EXPECT_NEAR(e.step.axis[a].mean, expected_mean[a], 1e-9) << eval::kAxisNames[a];
    EXPECT_NEAR(e.step.axis[a].std, expected_std[a], 1e-9) << eval::kAxisNames[a];
  }
  EXPECT_NEAR(e.step.t_rmse_m, std::sqrt(sx * sx + sy * sy), 1e-9);
  EXPECT_NEAR(e.step.r_rmse_deg, sr_deg, 1e-6);
  // RPE with delta 1 frame is the same per-step error.
  EXPECT_NEAR(e.rpe.t.rmse, e.step.t_rmse_m, 1e-12);
  EXPECT_EQ(e.rpe.pairs.size(), 200u);
}

TEST(Metrics, AteOfKnownPositionNoise) {
  const auto gt = straight_line(100, 1.0);
  auto est = gt;
  for (size_t i = 0; i < est.size(); ++i) est[i](2, 3) += (i % 2 ? -0.03 : 0.03);
  const eval::Ape a = eval::compute_ape(gt, est);
  EXPECT_NEAR(a.t.rmse, 0.03, kTight);
  EXPECT_NEAR(a.t.mean, 0.03, kTight);
  EXPECT_NEAR(a.t.std, 0.0, kTight);
  EXPECT_NEAR(a.r.max, 0.0, kTight);
}

TEST(Metrics, RpePairsFollowEvo) {
  const auto line = straight_line(23, 1.0);
  eval::RpeOptions o;
  o.delta = 5;
  EXPECT_EQ(eval::rpe_pairs(line, o), (std::vector<std::pair<size_t, size_t>>{{0, 5}, {5, 10}, {10, 15}, {15, 20}}));
  o.all_pairs = true;
  EXPECT_EQ(eval::rpe_pairs(line, o).size(), 18u);
  o.unit = eval::DeltaUnit::Meters;  // all pairs by path: (i, i + 5)
  const auto by_path = eval::rpe_pairs(line, o);
  ASSERT_EQ(by_path.size(), 18u);
  EXPECT_EQ(by_path.front(), (std::pair<size_t, size_t>{0, 5}));
  o.all_pairs = false;  // anchors where the accumulated path reaches 5 m; pose 0 is no anchor
  EXPECT_EQ(eval::rpe_pairs(line, o), (std::vector<std::pair<size_t, size_t>>{{5, 10}, {10, 15}, {15, 20}}));
  o.unit = eval::DeltaUnit::Frames;
  o.delta = 1.5;
  EXPECT_THROW(eval::rpe_pairs(line, o), ConfigError);
}

TEST(Metrics, DriftIsEmptyWhenThePathIsShorterThanEverySegment) {
  const auto gt = straight_line(6, 1.0);  // 5 m
  const eval::Drift d = eval::compute_drift(gt, gt, eval::handheld_segment_lengths_m());
  EXPECT_EQ(d.count, 0u);
  EXPECT_TRUE(std::isnan(d.t_pct));
  ASSERT_EQ(d.per_length.size(), 8u);
  EXPECT_TRUE(std::isnan(d.per_length[0].r_deg_per_m));
  EXPECT_DOUBLE_EQ(d.gt_path_length_m, 5.0);
  EXPECT_THROW(eval::compute_drift(gt, gt, {-1.0}), ConfigError);
}

TEST(Metrics, Sim3AlignmentCorrectsTheScaleOfRelativeMetrics) {
  const auto gt = curvy_gt(80);
  std::vector<Eigen::Matrix4d> est = gt;
  for (auto& T : est) T.topRightCorner<3, 1>() *= 0.5;  // monocular-like half scale
  const auto gt_t = make_trajectory(gt), est_t = make_trajectory(est);
  EXPECT_GT(eval::evaluate(gt_t, est_t, options_with(eval::AlignMode::SE3)).step.t_rmse_m, 0.4);
  const eval::Evaluation sim3 = eval::evaluate(gt_t, est_t, options_with(eval::AlignMode::Sim3));
  EXPECT_NEAR(sim3.alignment.scale, 2.0, 1e-9);
  EXPECT_NEAR(sim3.step.t_rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(sim3.ape.t.rmse, 0.0, 1e-8);
}

}  // namespace
}  // namespace lvo::test
