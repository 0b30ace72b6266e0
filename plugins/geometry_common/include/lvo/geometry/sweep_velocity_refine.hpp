#pragma once
// Continuous-time refinement: the rigid step and the velocity of the current sensor during its
// sweep, from the correspondences' firing times.
//
// A spinning lidar measures each column at its own time, so while the sensor moves (a hand-held
// sensor pitches and rolls with every step) the scan is bent. The host deskews both scans before
// matching: the reference with the sweep velocity estimated when it was the current scan, the
// current one with a guess (the last scan's). What the guess missed bends the current points by
// tau * (delta_omega x p + delta_v) for a point fired tau seconds into the sweep. This fit
// estimates T_prev_cur together with that correction, undoing the host's deskew (applied
// velocity w, v) and redoing it exactly as the host will, with w + delta_omega, v + delta_v:
//   p_raw = Exp(w tau)^-1 (p_cur - v tau),
//   r_i = p_prev_i - T_prev_cur (Exp((w + delta_omega) tau) p_raw + (v + delta_v) tau).
// (Correcting the deskewed point to first order instead leaves a bias of tau^2/2 (delta x w): mm
// at 20 m for a hand-held sensor.) Gauss-Newton with Huber weights and a weak prior pulling the
// correction to zero (it is only observable when the firing times spread over the sweep).
#include <span>

#include <Eigen/Core>

#include "lvo/geometry/rigid_motion.hpp"

namespace lvo::geometry {

struct SweepRefineOptions {
  int iterations = 6;
  double point_sigma_m = 0.03;               ///< residual scale: Huber threshold and unit of the prior
  double prior_sigma_angular_rad_per_s = 0.5;  ///< how far the correction may go without evidence
  double prior_sigma_linear_m_per_s = 1.0;
  bool use_weights = true;
};

struct SweepRefineResult {
  RigidMotion T_prev_cur;
  Eigen::Vector3d angular_correction_rad_per_s = Eigen::Vector3d::Zero();  ///< current frame
  Eigen::Vector3d linear_correction_m_per_s = Eigen::Vector3d::Zero();     ///< current frame
  double rmse_m = 0.0;  ///< of the used pairs under the refined model
};

/// `time_cur_s[i]`: firing time of pairs.p_cur_m[i] after the current scan's time; the current
/// points were deskewed with `applied_angular_rad_per_s` / `applied_linear_m_per_s`.
SweepRefineResult refine_with_sweep_velocity(const PointPairs& pairs, IndexSpan subset,
                                             std::span<const double> time_cur_s,
                                             const Eigen::Vector3d& applied_angular_rad_per_s,
                                             const Eigen::Vector3d& applied_linear_m_per_s, const RigidMotion& initial,
                                             const SweepRefineOptions& options);

}  // namespace lvo::geometry
