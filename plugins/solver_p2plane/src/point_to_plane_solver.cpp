#include "lvo/p2plane/point_to_plane_solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace lvo::p2plane {

namespace {

using geometry::RigidMotion;

/// IRLS weight rho'(r)/r of the dense kernel, 1 at r = 0. Geman-McClure
/// rho = (r^2/2) / (1 + r^2/s^2) gives w = 1 / (1 + r^2/s^2)^2: residuals beyond a few scales
/// (occlusions, moved objects, wrong associations) lose all pull.
double dense_weight(DenseKernel kernel, double r, double scale) {
  const double a = std::abs(r);
  if (kernel == DenseKernel::huber) return a <= scale ? 1.0 : scale / a;
  const double q = 1.0 + (r * r) / (scale * scale);
  return 1.0 / (q * q);
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

std::string format_failure(const char* what, double a, double b) {
  char msg[200];
  std::snprintf(msg, sizeof msg, what, a, b);
  return msg;
}

}  // namespace

RigidMotion apply_left_increment(const RigidMotion& T, const Eigen::Matrix<double, 6, 1>& xi) {
  const Eigen::Vector3d omega = xi.head<3>();
  const double angle = omega.norm();
  const Eigen::Matrix3d R_d =
      angle > 0.0 ? Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
  RigidMotion out;
  out.R_prev_cur = R_d * T.R_prev_cur;
  out.t_prev_cur = R_d * T.t_prev_cur + xi.tail<3>();
  return out;
}

void PointToPlaneSolver::accumulate_dense(const RigidMotion& T, double scale_m, NormalEquations& ne) {
  const double max_d2 = options_.max_distance_m * options_.max_distance_m;
  const double inlier_gate_m = 3.0 * options_.kernel_scale_end_m;
  const int wr = options_.window_rows, wc = options_.window_cols;
  const Eigen::Matrix3f R = T.R_prev_cur.cast<float>();
  const Eigen::Vector3f t = T.t_prev_cur.cast<float>();
  for (const Eigen::Vector3d& p_d : samples_m_) {
    const Eigen::Vector3f s = R * p_d.cast<float>() + t;  // the sample in the previous frame
    int row = 0, col = 0;
    if (!beams_.project(s.cast<double>(), row, col)) continue;
    // Nearest previous point within the window (projective association; the window absorbs
    // what the beam model and the subsampling miss).
    float best_d2 = std::numeric_limits<float>::infinity();
    int best_row = -1, best_col = -1;
    for (int r = std::max(0, row - wr); r <= std::min(prev_.height - 1, row + wr); ++r) {
      for (int dc = -wc; dc <= wc; ++dc) {
        const int c = prev_.wrap_col(col + dc);
        const std::size_t j = prev_.index(r, c);
        if (!prev_.is_valid(j)) continue;
        const float d2 = (prev_.point(j) - s).squaredNorm();
        if (d2 < best_d2) best_d2 = d2, best_row = r, best_col = c;
      }
    }
    if (best_row < 0 || best_d2 > max_d2) continue;
    const Eigen::Vector3f* n_f = normals_.at(best_row, best_col);
    if (!n_f) continue;
    const Eigen::Vector3d n = n_f->cast<double>();
    const Eigen::Vector3d q = prev_.point(prev_.index(best_row, best_col)).cast<double>();
    const Eigen::Vector3d s_d = T.apply(p_d);
    const double r = n.dot(s_d - q);  // point-to-plane residual, metres
    const double w = dense_weight(options_.kernel, r, scale_m);
    // d r / d xi for T <- Exp(xi) T: (s x n, n).
    Vector6d J;
    J.head<3>() = s_d.cross(n);
    J.tail<3>() = n;
    ne.H.selfadjointView<Eigen::Upper>().rankUpdate(J, w);
    ne.g.noalias() += (w * r) * J;
    ne.weight_sum += w;
    ++ne.dense;
    if (std::abs(r) <= inlier_gate_m) {
      ++ne.inliers;
      ne.inlier_sq_sum_m2 += r * r;
    }
  }
}

void PointToPlaneSolver::accumulate_features(const FeatureTerms& features, const RigidMotion& T,
                                             NormalEquations& ne) const {
  if (!(options_.feature_weight > 0.0)) return;
  for (const uint32_t i : features.indices) {
    const double w_pair = options_.use_feature_weights ? features.pairs.weight_of(i) : 1.0;
    if (!(w_pair > 0.0) || !std::isfinite(w_pair)) continue;
    const Eigen::Vector3d s = T.apply(features.pairs.p_cur_m[i]);
    const Eigen::Vector3d e = s - features.pairs.p_prev_m[i];  // point-to-point residual
    if (!e.allFinite()) continue;
    const double norm = e.norm();
    const double k = options_.feature_kernel_scale_m;
    const double w = options_.feature_weight * w_pair * (norm <= k ? 1.0 : k / norm);  // Huber IRLS
    // d e / d xi = [-[s]x, I].
    Eigen::Matrix<double, 3, 6> J;
    J.leftCols<3>() = -skew(s);
    J.rightCols<3>().setIdentity();
    ne.H.noalias() += w * J.transpose() * J;
    ne.g.noalias() += w * J.transpose() * e;
    ne.weight_sum += 3.0 * w;
    ++ne.features;
  }
}

PointToPlaneSolver::Step PointToPlaneSolver::solve_step(const NormalEquations& ne) const {
  Step step;
  // Scale rotations by the lever arm so that both blocks are metres, and normalise by the
  // weight: eigenvalues are then comparable between scans (1/3 per axis for isotropic normals).
  Vector6d S;
  S << Eigen::Vector3d::Constant(1.0 / lever_arm_m_), Eigen::Vector3d::Ones();
  Matrix6d H = ne.H.selfadjointView<Eigen::Upper>();
  if (!(ne.weight_sum > 0.0) || !H.allFinite() || !ne.g.allFinite()) return step;
  const Matrix6d Hs = S.asDiagonal() * H * S.asDiagonal() / ne.weight_sum;
  const Vector6d gs = S.asDiagonal() * ne.g / ne.weight_sum;
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(Hs);
  if (eig.info() != Eigen::Success) return step;
  const Vector6d lambda = eig.eigenvalues();  // ascending
  const double lambda_max = lambda[5];
  if (!(lambda_max > 0.0)) return step;
  step.condition = std::clamp(lambda[0] / lambda_max, 0.0, 1.0);
  // Gauss-Newton step restricted to the well-observed eigen-directions (solution remapping).
  Vector6d xs = Vector6d::Zero();
  for (int k = 0; k < 6; ++k) {
    if (lambda[k] < options_.degenerate_eigenvalue_ratio * lambda_max) {
      ++step.degenerate;
      continue;
    }
    const Vector6d v = eig.eigenvectors().col(k);
    xs -= (v.dot(gs) / lambda[k]) * v;
  }
  step.xi = S.asDiagonal() * xs;
  step.finite = step.xi.allFinite();
  return step;
}

DenseResult PointToPlaneSolver::solve(const OrganizedCloud& prev, const OrganizedCloud& cur, const FeatureTerms& features,
                                      const RigidMotion& seed) {
  DenseResult result;
  result.T_prev_cur = seed;
  if (!prev.usable() || !cur.usable()) {
    result.failure = "no organized scans";
    return result;
  }
  if (!beams_.fit(prev)) {
    result.failure = "too few returns to model the previous scan's beams";
    return result;
  }
  prev_ = prev;
  normals_.reset(prev, options_.normals);
  select_dense_samples(cur, options_.samples, samples_m_);
  if (samples_m_.size() < options_.min_associations) {
    result.failure = format_failure("%.0f usable pixels in the current scan, %.0f needed",
                                    static_cast<double>(samples_m_.size()), static_cast<double>(options_.min_associations));
    return result;
  }
  double sq_range = 0.0;
  for (const Eigen::Vector3d& p : samples_m_) sq_range += p.squaredNorm();
  lever_arm_m_ = std::max(1.0, std::sqrt(sq_range / static_cast<double>(samples_m_.size())));

  RigidMotion T = seed;
  double scale_m = std::max(options_.kernel_scale_start_m, options_.kernel_scale_end_m);
  NormalEquations ne;
  Step step;
  for (int it = 0; it < options_.max_iterations; ++it) {
    ne = NormalEquations{};
    accumulate_dense(T, scale_m, ne);
    if (ne.dense < options_.min_associations) {
      result.failure = format_failure("%.0f dense associations, %.0f needed", static_cast<double>(ne.dense),
                                      static_cast<double>(options_.min_associations));
      return result;
    }
    accumulate_features(features, T, ne);
    step = solve_step(ne);
    if (!step.finite) {
      result.failure = "the normal equations are not finite";
      return result;
    }
    T = apply_left_increment(T, step.xi);
    result.iterations = it + 1;
    const bool at_end_scale = scale_m <= options_.kernel_scale_end_m;
    if (at_end_scale && step.xi.head<3>().norm() < options_.convergence_rotation_rad &&
        step.xi.tail<3>().norm() < options_.convergence_translation_m)
      break;
    scale_m = std::max(options_.kernel_scale_end_m, 0.5 * scale_m);
  }
  // Trust check: a dense result far from the seed means the association locked onto the wrong
  // structure (or the seed was wrong, which the host's checks and the features cover better).
  const double moved_m = (T.t_prev_cur - seed.t_prev_cur).norm();
  const double turned_rad = geometry::rotation_angle_between(T.R_prev_cur, seed.R_prev_cur);
  if (moved_m > options_.max_correction_m || turned_rad > options_.max_correction_rad) {
    result.failure = format_failure("the dense result moved %.3f m / %.2f deg from the seed", moved_m, turned_rad * 180.0 / std::numbers::pi);
    return result;
  }
  if (ne.inliers < options_.min_associations / 2) {
    result.failure = format_failure("%.0f dense residuals within 3 kernel scales, %.0f needed",
                                    static_cast<double>(ne.inliers), static_cast<double>(options_.min_associations / 2));
    return result;
  }
  result.T_prev_cur = T;
  result.dense_ok = true;
  result.associations = ne.inliers;
  result.features_used = ne.features;
  result.rmse_m = std::sqrt(ne.inlier_sq_sum_m2 / static_cast<double>(ne.inliers));
  result.condition = step.condition;
  result.degenerate_directions = step.degenerate;
  return result;
}

}  // namespace lvo::p2plane
