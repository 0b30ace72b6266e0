#include "lvo/geometry/point_spread.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace lvo::geometry {

namespace {

double pair_weight(const PointPairs& pairs, uint32_t i, bool use_weights) {
  return use_weights ? pairs.weight_of(i) : 1.0;
}

void accumulate_centroids(const PointPairs& pairs, IndexSpan indices, bool use_weights, PairMoments& m) {
  for (const uint32_t i : indices) {
    const double w = pair_weight(pairs, i, use_weights);
    if (!(w > 0.0)) continue;
    m.weight_sum += w;
    ++m.num_used;
    m.centroid_prev_m += w * pairs.p_prev_m[i];
    m.centroid_cur_m += w * pairs.p_cur_m[i];
  }
  if (m.weight_sum > 0.0) {
    m.centroid_prev_m /= m.weight_sum;
    m.centroid_cur_m /= m.weight_sum;
  }
}

void accumulate_centred_products(const PointPairs& pairs, IndexSpan indices, bool use_weights, PairMoments& m) {
  for (const uint32_t i : indices) {
    const double w = pair_weight(pairs, i, use_weights);
    if (!(w > 0.0)) continue;
    const Eigen::Vector3d q_prev = pairs.p_prev_m[i] - m.centroid_prev_m;
    const Eigen::Vector3d q_cur = pairs.p_cur_m[i] - m.centroid_cur_m;
    m.cross_covariance_m2.noalias() += w * q_prev * q_cur.transpose();
    m.scatter_prev_m2.noalias() += w * q_prev * q_prev.transpose();
    m.scatter_cur_m2.noalias() += w * q_cur * q_cur.transpose();
    m.mean_sq_range_prev_m2 += w * pairs.p_prev_m[i].squaredNorm();
    m.mean_sq_range_cur_m2 += w * pairs.p_cur_m[i].squaredNorm();
  }
  if (m.weight_sum > 0.0) {
    const double inv_w = 1.0 / m.weight_sum;
    m.cross_covariance_m2 *= inv_w;
    m.scatter_prev_m2 *= inv_w;
    m.scatter_cur_m2 *= inv_w;
    m.mean_sq_range_prev_m2 *= inv_w;
    m.mean_sq_range_cur_m2 *= inv_w;
  }
}

}  // namespace

PairMoments compute_pair_moments(const PointPairs& pairs, IndexSpan indices, bool use_weights) {
  PairMoments m;
  accumulate_centroids(pairs, indices, use_weights, m);
  accumulate_centred_products(pairs, indices, use_weights, m);
  return m;
}

SpreadConditioning assess_spread(const Eigen::Matrix3d& scatter_m2, double mean_sq_range_m2) {
  // Eigenvalues ascending; clamp tiny negatives from rounding (the scatter is PSD).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter_m2, Eigen::EigenvaluesOnly);
  const double l0 = std::max(eig.eigenvalues()(0), 0.0);
  const double l1 = std::max(eig.eigenvalues()(1), 0.0);
  const double l2 = std::max(eig.eigenvalues()(2), 0.0);
  SpreadConditioning s;
  s.shape_condition = (l1 + l2) > 0.0 ? (l0 + l1) / (l1 + l2) : 0.0;
  s.lever_arm_m = std::sqrt(l0 + l1);
  s.rms_range_m = std::sqrt(std::max(mean_sq_range_m2, 0.0));
  return s;
}

SpreadConditioning worse_of(const SpreadConditioning& a, const SpreadConditioning& b) {
  SpreadConditioning s;
  s.shape_condition = std::min(a.shape_condition, b.shape_condition);
  s.lever_arm_m = std::min(a.lever_arm_m, b.lever_arm_m);
  s.rms_range_m = std::max(a.rms_range_m, b.rms_range_m);
  return s;
}

}  // namespace lvo::geometry
