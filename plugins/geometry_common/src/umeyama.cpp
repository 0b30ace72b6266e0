#include "lvo/geometry/umeyama.hpp"

#include <cmath>
#include <cstdio>

#include <Eigen/LU>
#include <Eigen/SVD>

namespace lvo::geometry {

Eigen::Matrix3d rotation_from_cross_covariance(const Eigen::Matrix3d& cross_covariance_m2) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cross_covariance_m2, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) S(2, 2) = -1.0;
  return svd.matrixU() * S * svd.matrixV().transpose();
}

UmeyamaFit fit_umeyama(const PointPairs& pairs, IndexSpan indices, bool use_weights) {
  const PairMoments m = compute_pair_moments(pairs, indices, use_weights);
  UmeyamaFit fit;
  fit.num_used = m.num_used;
  fit.weight_sum = m.weight_sum;
  if (m.num_used == 0) return fit;
  fit.T_prev_cur.R_prev_cur = rotation_from_cross_covariance(m.cross_covariance_m2);
  // t = mu_prev - R mu_cur (eq. 41, scale 1).
  fit.T_prev_cur.t_prev_cur = m.centroid_prev_m - fit.T_prev_cur.R_prev_cur * m.centroid_cur_m;
  fit.spread = worse_of(assess_spread(m.scatter_prev_m2, m.mean_sq_range_prev_m2),
                        assess_spread(m.scatter_cur_m2, m.mean_sq_range_cur_m2));
  return fit;
}

std::optional<std::string> degeneracy_reason(const UmeyamaFit& fit, const DegeneracyLimits& limits) {
  char msg[256];
  if (fit.num_used < limits.min_correspondences || fit.num_used < 3) {
    std::snprintf(msg, sizeof msg, "%zu usable correspondences, at least %zu needed", fit.num_used,
                  limits.min_correspondences < 3 ? std::size_t{3} : limits.min_correspondences);
    return std::string(msg);
  }
  if (!(fit.spread.shape_condition >= limits.min_shape_condition)) {
    std::snprintf(msg, sizeof msg,
                  "degenerate point spread: condition %.3g < %.3g (points nearly collinear, lever arm %.3g m)",
                  fit.spread.shape_condition, limits.min_shape_condition, fit.spread.lever_arm_m);
    return std::string(msg);
  }
  if (!(fit.spread.relative_spread() >= limits.min_relative_spread)) {
    std::snprintf(msg, sizeof msg,
                  "degenerate point spread: lever arm %.3g m at RMS range %.3g m (relative %.3g < %.3g): "
                  "the points are a patch too small for its distance",
                  fit.spread.lever_arm_m, fit.spread.rms_range_m, fit.spread.relative_spread(),
                  limits.min_relative_spread);
    return std::string(msg);
  }
  return std::nullopt;
}

double rmse_m(const PointPairs& pairs, IndexSpan indices, const RigidMotion& T_prev_cur) {
  if (indices.empty()) return 0.0;
  double sum_sq = 0.0;
  for (const uint32_t i : indices) sum_sq += (pairs.p_prev_m[i] - T_prev_cur.apply(pairs.p_cur_m[i])).squaredNorm();
  return std::sqrt(sum_sq / static_cast<double>(indices.size()));
}

}  // namespace lvo::geometry
