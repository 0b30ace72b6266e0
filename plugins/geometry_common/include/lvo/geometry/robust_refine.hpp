#pragma once
// Levenberg-Marquardt refinement of a rigid motion on point-to-point residuals
// r_i = p_prev_i - (R p_cur_i + t) with a robust kernel, solved by iteratively reweighted
// least squares. Without a kernel the closed-form Umeyama fit is already the exact optimum;
// the refinement pays off when a few outliers survived rejection (the kernel caps their pull).
#include <optional>
#include <string_view>

#include "lvo/geometry/rigid_motion.hpp"

namespace lvo::geometry {

enum class RobustKernel { none, huber, cauchy };

/// "none" | "huber" | "cauchy"; nullopt otherwise.
std::optional<RobustKernel> robust_kernel_from_string(std::string_view name);

struct RefineOptions {
  int max_iterations = 10;            ///< accepted LM steps at most
  RobustKernel kernel = RobustKernel::huber;
  double kernel_scale_m = 0.1;        ///< residual norm where the kernel departs from quadratic
  bool use_weights = true;            ///< multiply by the correspondence weights
};

struct RefineReport {
  int iterations = 0;         ///< accepted steps
  double initial_cost = 0.0;  ///< robust cost sum w rho(|r|), m^2
  double final_cost = 0.0;
  bool converged = false;     ///< stopped because no step lowers the cost (not the iteration limit)
};

/// Robust cost rho(s) of a residual norm s (Huber: s^2/2 | k s - k^2/2; Cauchy:
/// k^2/2 log(1 + s^2/k^2); none: s^2/2).
double robust_cost(RobustKernel kernel, double scale_m, double residual_norm_m);
/// IRLS weight rho'(s)/s (Huber: 1 | k/s; Cauchy: 1 / (1 + s^2/k^2); none: 1).
double irls_weight(RobustKernel kernel, double scale_m, double residual_norm_m);

/// Sum over `indices` of w_i rho(|r_i|) at T_prev_cur.
double total_robust_cost(const PointPairs& pairs, IndexSpan indices, const RigidMotion& T_prev_cur,
                         const RefineOptions& options);

/// Refines `initial` (typically the Umeyama fit). Never returns a motion with higher robust
/// cost than `initial`.
RigidMotion refine_levenberg_marquardt(const PointPairs& pairs, IndexSpan indices, const RigidMotion& initial,
                                       const RefineOptions& options, RefineReport* report = nullptr);

}  // namespace lvo::geometry
