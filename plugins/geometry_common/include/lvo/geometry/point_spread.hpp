#pragma once
// Weighted first and second moments of a set of correspondences, and how well their spread
// conditions a rigid fit.
#include <cstddef>

#include <Eigen/Core>

#include "lvo/geometry/rigid_motion.hpp"

namespace lvo::geometry {

/// Weighted moments over an index subset (Umeyama 1991, eqs. 34-38, with weights; all
/// normalised by the weight sum W = sum w_i).
struct PairMoments {
  double weight_sum = 0.0;
  std::size_t num_used = 0;  ///< pairs in the subset with weight > 0
  Eigen::Vector3d centroid_prev_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d centroid_cur_m = Eigen::Vector3d::Zero();
  /// Sigma = sum w (p_prev - mu_prev)(p_cur - mu_cur)^T / W, m^2 (eq. 38).
  Eigen::Matrix3d cross_covariance_m2 = Eigen::Matrix3d::Zero();
  /// sum w (p - mu)(p - mu)^T / W for each cloud, m^2.
  Eigen::Matrix3d scatter_prev_m2 = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d scatter_cur_m2 = Eigen::Matrix3d::Zero();
  /// sum w |p|^2 / W for each cloud, m^2 (squared RMS range from the sensor origin).
  double mean_sq_range_prev_m2 = 0.0;
  double mean_sq_range_cur_m2 = 0.0;
};

/// Two-pass (centroid, then centred sums) so that points tens of metres from the origin keep
/// their digits. Weights are ignored (all 1) when use_weights is false; non-positive weights
/// drop a pair.
PairMoments compute_pair_moments(const PointPairs& pairs, IndexSpan indices, bool use_weights);

/// How well a point cloud's spread determines a rotation.
///
/// For centred points q_i with scatter C (eigenvalues l0 <= l1 <= l2), the Gauss-Newton
/// information of a small rotation w is sum |w x q_i|^2 = w^T (trace(C) I - C) w, whose
/// eigenvalues are l1+l2, l0+l2, l0+l1. Hence:
///  - shape_condition = (l0 + l1) / (l1 + l2): smallest / largest singular value of that
///    rotational information matrix. 0 for collinear points (rotation about the line is free);
///    > 0 for planar sets, which determine a rigid motion fine (l0 = 0 alone is not degenerate).
///  - lever_arm_m = sqrt(l0 + l1): RMS distance of the points from their principal axis; a
///    rotation error e about the weakest axis moves the points by about e * lever_arm_m.
///  - relative_spread = lever_arm_m / rms_range_m: lifted LiDAR points have noise growing with
///    range (angular quantisation), so a patch that is small compared with its distance (a far
///    wall seen through a few pixels) gives a rotation error ~ angular noise / relative_spread,
///    and a sensor translation error that grows with the range on top.
struct SpreadConditioning {
  double shape_condition = 0.0;
  double lever_arm_m = 0.0;
  double rms_range_m = 0.0;

  double relative_spread() const { return rms_range_m > 0.0 ? lever_arm_m / rms_range_m : 0.0; }
};

SpreadConditioning assess_spread(const Eigen::Matrix3d& scatter_m2, double mean_sq_range_m2);

/// Component-wise worse (smaller shape condition and lever arm, larger range) of two clouds.
SpreadConditioning worse_of(const SpreadConditioning& a, const SpreadConditioning& b);

}  // namespace lvo::geometry
