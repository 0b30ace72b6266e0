#pragma once
// Closed-form least-squares rigid alignment (Umeyama 1991, "Least-squares estimation of
// transformation parameters between two point patterns", without scale; = Kabsch with the
// reflection fix): minimises sum w_i |p_prev_i - (R p_cur_i + t)|^2.
#include <cstddef>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "lvo/geometry/point_spread.hpp"
#include "lvo/geometry/rigid_motion.hpp"

namespace lvo::geometry {

struct UmeyamaFit {
  RigidMotion T_prev_cur;
  SpreadConditioning spread;  ///< worse of the prev and cur clouds
  std::size_t num_used = 0;   ///< pairs with weight > 0 (0: nothing was fitted, identity)
  double weight_sum = 0.0;
};

/// R = U S V^T from the SVD Sigma = U D V^T of the cross-covariance (eq. 40), with
/// S = diag(1, 1, det(U) det(V)) so that R is a rotation, never a reflection (eqs. 39 and 43;
/// the det(U)det(V) form covers the rank-2 planar case too).
Eigen::Matrix3d rotation_from_cross_covariance(const Eigen::Matrix3d& cross_covariance_m2);

/// Weighted fit over `indices` (use_weights = false: all weights 1). The caller decides whether
/// the spread is good enough (degeneracy_reason); the fit itself never fails.
UmeyamaFit fit_umeyama(const PointPairs& pairs, IndexSpan indices, bool use_weights);

/// Thresholds below which a fit is reported as degenerate instead of as a pose.
struct DegeneracyLimits {
  std::size_t min_correspondences = 3;
  double min_shape_condition = 1e-3;
  double min_relative_spread = 0.0;
};

/// nullopt if `fit` is usable; else a message with the offending numbers.
std::optional<std::string> degeneracy_reason(const UmeyamaFit& fit, const DegeneracyLimits& limits);

/// sqrt(mean |p_prev - T p_cur|^2) over `indices`, unweighted, metres.
double rmse_m(const PointPairs& pairs, IndexSpan indices, const RigidMotion& T_prev_cur);

}  // namespace lvo::geometry
