// runner.keyframe_anchoring's bookkeeping: scan-to-scan steps corrected towards registrations
// against a keyframe, on synthetic poses with a known drift.
#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "lvo/pipeline/keyframe_anchor.hpp"

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Eigen::Matrix4d motion(const Eigen::Vector3d& rotation_vector_rad, const Eigen::Vector3d& t_m) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  if (rotation_vector_rad.norm() > 0)
    T.topLeftCorner<3, 3>() = Eigen::AngleAxisd(rotation_vector_rad.norm(), rotation_vector_rad.normalized()).toRotationMatrix();
  T.topRightCorner<3, 1>() = t_m;
  return T;
}

double translation_m(const Eigen::Matrix4d& T) { return T.topRightCorner<3, 1>().norm(); }
double angle_deg(const Eigen::Matrix4d& T) { return Eigen::AngleAxisd(Eigen::Matrix3d(T.topLeftCorner<3, 3>())).angle() / kDeg; }

/// A walk along x with a slow turn; the "measured" steps carry a constant bias (the drift that
/// chaining adds up), the anchor registrations are exact.
struct DriftingWalk {
  static constexpr int kScans = 400;
  std::vector<Eigen::Matrix4d> T_world_true{Eigen::Matrix4d::Identity()};
  std::vector<Eigen::Matrix4d> measured_steps;
  const Eigen::Matrix4d bias = motion(Eigen::Vector3d(0.02, -0.01, 0.015) * kDeg, Eigen::Vector3d(0.0004, -0.0002, 0.0001));
  DriftingWalk() {
    for (int k = 1; k < kScans; ++k) {
      const Eigen::Matrix4d step = motion(Eigen::Vector3d(0, 0, 0.3 * std::sin(0.02 * k)) * kDeg, Eigen::Vector3d(0.13, 0, 0));
      T_world_true.push_back(T_world_true.back() * step);
      measured_steps.push_back(step * bias);
    }
  }
};

/// Runs the anchor over the walk the way the pipeline does; returns the output poses.
std::vector<Eigen::Matrix4d> anchored(const DriftingWalk& walk, const lvo::KeyframeAnchorOptions& o, double* max_step_change_m,
                                      double* max_step_change_deg, int* registrations) {
  lvo::KeyframeAnchor anchor(o);
  std::vector<Eigen::Matrix4d> out{Eigen::Matrix4d::Identity()};
  Eigen::Matrix4d T_world_anchor = Eigen::Matrix4d::Identity();  // the true pose of the anchor scan
  anchor.set_anchor();
  *max_step_change_m = *max_step_change_deg = 0.0;
  *registrations = 0;
  for (int k = 1; k < DriftingWalk::kScans; ++k) {
    const Eigen::Matrix4d& step = walk.measured_steps[static_cast<size_t>(k - 1)];
    const Eigen::Matrix4d corrected = anchor.correct_step(step);
    const Eigen::Matrix4d change = step.inverse() * corrected;
    *max_step_change_m = std::max(*max_step_change_m, translation_m(change));
    *max_step_change_deg = std::max(*max_step_change_deg, angle_deg(change));
    out.push_back(out.back() * corrected);
    if (anchor.registration_due()) {
      EXPECT_TRUE(anchor.add_registration(T_world_anchor.inverse() * walk.T_world_true[static_cast<size_t>(k)]));
      ++*registrations;
    }
    if (anchor.wants_new_anchor()) {
      anchor.set_anchor();
      T_world_anchor = walk.T_world_true[static_cast<size_t>(k)];
    }
  }
  return out;
}

TEST(KeyframeAnchor, ExactRegistrationsRemoveTheDriftOfTheChainWithSmallCorrectionsPerStep) {
  const DriftingWalk walk;
  std::vector<Eigen::Matrix4d> chained{Eigen::Matrix4d::Identity()};
  for (const Eigen::Matrix4d& s : walk.measured_steps) chained.push_back(chained.back() * s);
  const Eigen::Matrix4d chain_end = walk.T_world_true.back().inverse() * chained.back();

  const lvo::KeyframeAnchorOptions options;  // every 4 scans, gain 0.35, anchors 1 m apart
  double max_dt_m = 0, max_dr_deg = 0;
  int registrations = 0;
  const std::vector<Eigen::Matrix4d> out = anchored(walk, options, &max_dt_m, &max_dr_deg, &registrations);
  const Eigen::Matrix4d end = walk.T_world_true.back().inverse() * out.back();
  std::printf("51.9 m walk, biased steps: chained end error %.3f m / %.3f deg; anchored %.4f m / %.4f deg "
              "(%d registrations; largest change of a step %.2f mm / %.4f deg)\n",
              translation_m(chain_end), angle_deg(chain_end), translation_m(end), angle_deg(end),
              registrations, 1e3 * max_dt_m, max_dr_deg);
  EXPECT_GT(translation_m(chain_end), 0.5) << "the test's drift must be large";
  EXPECT_LT(translation_m(end), 0.05 * translation_m(chain_end));
  EXPECT_LT(angle_deg(end), 0.05 * angle_deg(chain_end));
  // Registrations every 4 scans plus one at each handover to a new anchor (every ~8 scans).
  EXPECT_GE(registrations, (DriftingWalk::kScans - 1) / options.every_scans);
  // The correction is spread: no step moves by more than a share of a few steps' bias.
  EXPECT_LT(max_dt_m, 0.003);
  EXPECT_LT(max_dr_deg, 3.0 * 0.027);
}

TEST(KeyframeAnchor, TheCorrectionIsNotUndoneWhenTheAnchorChanges) {
  // Anchors 1 m (8 scans) apart, registered only when they hand over: the new anchor must
  // continue the chain of registrations (and keep the correction still pending), or each
  // handover would restart from the drifted output and the anchors would drift with it.
  const DriftingWalk walk;
  lvo::KeyframeAnchorOptions every_anchor_only;
  every_anchor_only.every_scans = 8;
  double dt = 0, dr = 0;
  int registrations = 0;
  const std::vector<Eigen::Matrix4d> out = anchored(walk, every_anchor_only, &dt, &dr, &registrations);
  std::vector<Eigen::Matrix4d> chained{Eigen::Matrix4d::Identity()};
  for (const Eigen::Matrix4d& s : walk.measured_steps) chained.push_back(chained.back() * s);
  const double chain_err_m = translation_m(walk.T_world_true.back().inverse() * chained.back());
  const double end_err_m = translation_m(walk.T_world_true.back().inverse() * out.back());
  std::printf("handover registrations only (%d): end error %.4f m against %.3f m chained\n", registrations, end_err_m, chain_err_m);
  EXPECT_LT(end_err_m, 0.1 * chain_err_m);
}

TEST(KeyframeAnchor, ARegistrationFarFromTheChainIsNotUsed) {
  lvo::KeyframeAnchor anchor{lvo::KeyframeAnchorOptions{}};
  anchor.set_anchor();
  const Eigen::Matrix4d step = motion(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0, 0));
  anchor.correct_step(step);
  EXPECT_FALSE(anchor.add_registration(anchor.T_anchor_cur() * motion(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.3, 0, 0))));
  EXPECT_FALSE(anchor.add_registration(anchor.T_anchor_cur() * motion(Eigen::Vector3d(0, 0, 2.0 * kDeg), Eigen::Vector3d::Zero())));
  // Nothing pending: the next step is output unchanged.
  EXPECT_TRUE(anchor.correct_step(step).isApprox(step, 1e-12));
  EXPECT_TRUE(anchor.add_registration(anchor.T_anchor_cur() * motion(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.01, 0, 0))));
  EXPECT_FALSE(anchor.correct_step(step).isApprox(step, 1e-9));
}

}  // namespace
