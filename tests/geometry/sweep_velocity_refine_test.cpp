// Continuous-time step refinement (lvo/geometry/sweep_velocity_refine.hpp): two scans of a
// static scene from a sensor whose velocity changes between the sweeps; both deskewed with the
// same (wrong) guess as the host would. The fit must recover the step and the second sweep's
// velocity correction, where the rigid fit alone is off by tenths of a degree.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "lvo/geometry/sweep_velocity_refine.hpp"
#include "lvo/geometry/umeyama.hpp"

namespace {

using lvo::geometry::RigidMotion;
using Vec3 = Eigen::Vector3d;
constexpr double kSweep_s = 0.1;

Eigen::Matrix3d exp_so3(const Vec3& w) {
  const double a = w.norm();
  return a > 1e-15 ? Eigen::AngleAxisd(a, w / a).toRotationMatrix() : Eigen::Matrix3d::Identity();
}

struct Pose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Vec3 t = Vec3::Zero();
};
/// Pose tau into a sweep that starts at `start` with body velocity (w, v).
Pose during_sweep(const Pose& start, const Vec3& w, const Vec3& v, double tau) {
  return {start.R * exp_so3(w * tau), start.R * (v * tau) + start.t};
}

struct Pairs {
  std::vector<Vec3> prev, cur;
  std::vector<double> weight, time_cur_s;
  Pose T_prev_cur;  // truth
  Vec3 w_cur, v_cur, w_guess, v_guess;
};

/// A spinning sensor's view of points around it: each point is fired when the head points at it.
Pairs make_pairs(double noise_m, uint64_t seed) {
  Pairs out;
  const Vec3 w_prev(0.05, 0.2, 0.1), v_prev(1.2, 0.05, 0.02);  // a hand-held sensor pitching and turning
  out.w_cur = Vec3(0.02, -0.1, 0.12);
  out.v_cur = Vec3(1.25, -0.03, 0.0);
  out.w_guess = w_prev + Vec3(0.0, 0.1, 0.05);  // the host's guess misses differently from the truth
  out.v_guess = v_prev + Vec3(0.3, 0.0, 0.0);
  const Pose start_prev;
  const Pose start_cur = during_sweep(start_prev, w_prev, v_prev, kSweep_s);
  out.T_prev_cur = start_cur;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, noise_m);
  const auto observe = [](const Vec3& X, const Pose& start, const Vec3& w, const Vec3& v, double& tau) {
    tau = 0.0;
    for (int it = 0; it < 5; ++it) {  // fired when the rotating head points at it
      const Pose P = during_sweep(start, w, v, tau);
      const Vec3 local = P.R.transpose() * (X - P.t);
      double f = (M_PI - std::atan2(local.y(), local.x())) / (2 * M_PI);
      tau = (f - std::floor(f)) * kSweep_s;
    }
    const Pose P = during_sweep(start, w, v, tau);
    return Vec3(P.R.transpose() * (X - P.t));
  };
  const auto deskew = [](const Vec3& p, double tau, const Vec3& w, const Vec3& v) { return Vec3(exp_so3(w * tau) * p + v * tau); };
  for (int i = 0; i < 400; ++i) {
    const double az = 2 * M_PI * u01(rng), el = 0.6 * (u01(rng) - 0.5), r = 5 + 25 * u01(rng);
    const Vec3 X(r * std::cos(el) * std::cos(az), r * std::cos(el) * std::sin(az), r * std::sin(el) + 0.3);
    double tau_prev = 0, tau_cur = 0;
    const Vec3 q = observe(X, start_prev, w_prev, v_prev, tau_prev);
    const Vec3 p = observe(X, start_cur, out.w_cur, out.v_cur, tau_cur);
    const Vec3 n1(noise(rng), noise(rng), noise(rng)), n2(noise(rng), noise(rng), noise(rng));
    out.prev.push_back(deskew(q, tau_prev, out.w_guess, out.v_guess) + n1);
    out.cur.push_back(deskew(p, tau_cur, out.w_guess, out.v_guess) + n2);
    out.weight.push_back(1.0);
    out.time_cur_s.push_back(tau_cur);
  }
  return out;
}

double rotation_error_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle() * 180.0 / M_PI;
}

struct Fit {
  RigidMotion rigid;
  lvo::geometry::SweepRefineResult sweep;
};

Fit fit(const Pairs& d, const lvo::geometry::SweepRefineOptions& options) {
  const lvo::geometry::PointPairs view{d.prev, d.cur, d.weight};
  std::vector<uint32_t> all(d.prev.size());
  for (uint32_t i = 0; i < all.size(); ++i) all[i] = i;
  Fit f;
  f.rigid = lvo::geometry::fit_umeyama(view, all, true).T_prev_cur;
  f.sweep = lvo::geometry::refine_with_sweep_velocity(view, all, d.time_cur_s, d.w_guess, d.v_guess, f.rigid, options);
  return f;
}

TEST(SweepVelocityRefine, RecoversTheStepAndTheSweepCorrectionNoiseFree) {
  const Pairs d = make_pairs(0.0, 1);
  lvo::geometry::SweepRefineOptions options;
  options.prior_sigma_linear_m_per_s = 1.0;  // let the linear part be estimated too
  const Fit f = fit(d, options);
  EXPECT_GT(rotation_error_deg(f.rigid.R_prev_cur, d.T_prev_cur.R), 0.1);  // the rigid fit alone is bent
  EXPECT_LT(rotation_error_deg(f.sweep.T_prev_cur.R_prev_cur, d.T_prev_cur.R), 0.005);
  EXPECT_LT((f.sweep.T_prev_cur.t_prev_cur - d.T_prev_cur.t).norm(), 0.001);
  // Only the difference between the sweeps is observable: the correction is the change of
  // angular velocity between them (the guess's error is common to both scans).
  EXPECT_LT((f.sweep.angular_correction_rad_per_s - (d.w_cur - Vec3(0.05, 0.2, 0.1))).norm(), 0.005);
}

TEST(SweepVelocityRefine, WithNoiseTheRotationStaysWithinHundredthsOfADegree) {
  lvo::geometry::SweepRefineOptions options;
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const Pairs d = make_pairs(0.01, seed);
    const Fit f = fit(d, options);
    EXPECT_LT(rotation_error_deg(f.sweep.T_prev_cur.R_prev_cur, d.T_prev_cur.R), 0.03) << "seed " << seed;
    EXPECT_LT((f.sweep.T_prev_cur.t_prev_cur - d.T_prev_cur.t).norm(), 0.01) << "seed " << seed;
    EXPECT_TRUE(f.sweep.T_prev_cur.matrix().allFinite());
  }
}

TEST(SweepVelocityRefine, NoTimeSpreadKeepsTheCorrectionAtThePrior) {
  Pairs d = make_pairs(0.0, 2);
  std::fill(d.time_cur_s.begin(), d.time_cur_s.end(), 0.0);  // nothing to observe the velocity from
  const Fit f = fit(d, lvo::geometry::SweepRefineOptions{});
  EXPECT_LT(f.sweep.angular_correction_rad_per_s.norm(), 1e-6);
  EXPECT_TRUE(f.sweep.T_prev_cur.matrix().allFinite());
}

}  // namespace
