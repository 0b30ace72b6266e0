#include "lvo/p2plane/point_to_plane_solver.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace lvo::p2plane {

namespace {

using geometry::RigidMotion;
/// Dynamic size up to the state dimension, without heap allocations.
using MatrixX12 = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 12, 12>;
using VectorX12 = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 12, 1>;

/// A tenth of a pixel's footprint at 10 m (6 mrad pixels): smaller steps keep the associations.
constexpr double kReassociateStepM = 0.006;
/// Full association passes at most (after the coarse ones): later steps are sub-centimetre
/// refinements on the same surfaces, and each pass is most of an iteration's cost.
constexpr int kMaxAssociationPasses = 3;
/// Every kCoarseStride-th sample while the kernel is wide (a few thousand pull the pose in).
constexpr int kCoarseStride = 8;
constexpr double kMeanFiringTimeS = 0.05;  ///< half a 10 Hz sweep

/// IRLS weight rho'(r)/r of the dense kernel, 1 at r = 0. Geman-McClure
/// rho = (r^2/2) / (1 + r^2/s^2) gives w = 1 / (1 + r^2/s^2)^2: residuals beyond a few scales
/// (occlusions, moved objects, wrong associations) lose all pull.
double dense_weight(DenseKernel kernel, double r, double scale) {
  const double a = std::abs(r);
  if (kernel == DenseKernel::huber) return a <= scale ? 1.0 : scale / a;
  const double q = 1.0 + (r * r) / (scale * scale);
  return 1.0 / (q * q);
}

/// rho''(r) of the same kernels (1 at r = 0): how the gradient rho'(r) changes with the residual.
/// Geman-McClure: (1 - 3 r^2/s^2) / (1 + r^2/s^2)^3, clamped at 0: beyond s / sqrt(3) it is
/// negative, and a few such residuals made the response swing (walk 0.029 -> 0.048 deg per step
/// with deskew_response). The IRLS weight instead moved the solution of a bent pair 25-35 % off.
double dense_curvature(DenseKernel kernel, double r, double scale) {
  if (kernel == DenseKernel::huber) return std::abs(r) <= scale ? 1.0 : 0.0;
  const double x = (r * r) / (scale * scale), q = 1.0 + x;
  return std::max(0.0, (1.0 - 3.0 * x) / (q * q * q));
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


Eigen::Vector3d PointToPlaneSolver::sample_point(std::size_t k) const {
  return continuous_time() ? cur_sweep_->redo(samples_[k].p_m, sample_column_[k]) : samples_[k].p_m;
}

void PointToPlaneSolver::associate(const RigidMotion& T, int stride) {
  associations_.clear();
  const float max_d2 = static_cast<float>(options_.max_distance_m * options_.max_distance_m);
  const int wr = options_.window_rows, wc = options_.window_cols;
  const Eigen::Matrix3f R = T.R_prev_cur.cast<float>();
  const Eigen::Vector3f t = T.t_prev_cur.cast<float>();
  const bool deskewed = prev_sweep_ && prev_sweep_->active();
  // In blocks of samples: the projections (arithmetic only) come first and prefetch the previous
  // scan's pixels they will read; the window searches then find the best pixels and prefetch
  // their normals' neighbourhoods; the normals and the interpolation come last. Short loops that
  // each do one thing overlap better than one long branchy loop (and the prefetches gain a few
  // per cent more). The arithmetic and the order of the associations are exactly those of a
  // single loop, so the result is unchanged.
  const std::size_t n = samples_.size(), step = static_cast<std::size_t>(stride);
  std::size_t k = 0;
  while (k < n) {
    std::size_t m = 0;
    for (; k < n && m < kAssociationBlock; k += step) {
      const Eigen::Vector3f s = R * sample_point(k).cast<float>() + t;  // the sample in the previous frame
      int row = 0, col = 0;
      double row_f = 0, col_f = 0;
      if (!beams_.project(s.cast<double>(), row, col, row_f, col_f)) continue;
      // A deskewed reference: the pixel is where s would have been measured, i.e. s moved back
      // by the deskew of the column it projects to. One fixed-point step: the first guess is a few
      // columns off, and the firing time changes by 0.1 ms per column.
      if (deskewed && !beams_.project(prev_sweep_->fired(s, row, col).cast<double>(), row, col, row_f, col_f)) continue;
      Pending& p = pending_[m++];
      p.s = s;
      p.sample = static_cast<uint32_t>(k);
      p.row = row;
      p.col = col;
      p.row_f = row_f;
      p.col_f = col_f;
      prefetch_window(row, col, row_f, col_f);
    }
    for (std::size_t i = 0; i < m; ++i) {
      Pending& p = pending_[i];
      // The previous point within the window closest to the RAY through s (projective
      // association; no k-d tree). Not the 3D-nearest: range noise is along the beams, and picking
      // the candidate whose noise brings it nearest to s would pull every residual towards zero at
      // the current estimate, i.e. bias the result towards the seed.
      const Eigen::Vector3f& s = p.s;
      const Eigen::Vector3f ray = s.normalized();
      float best_d2 = std::numeric_limits<float>::infinity();
      std::size_t best = 0;
      bool found = false;
      for (int r = std::max(0, p.row - wr); r <= std::min(prev_.height - 1, p.row + wr); ++r) {
        for (int dc = -wc; dc <= wc; ++dc) {
          const std::size_t j = prev_.index(r, prev_.wrap_col(p.col + dc));
          if (!prev_.is_valid(j)) continue;
          const Eigen::Vector3f d = prev_.point(j) - s;
          const float d2 = d.squaredNorm();
          if (d2 > max_d2) continue;
          const float along = d.dot(ray);
          const float off_ray2 = d2 - along * along;
          if (off_ray2 < best_d2) best_d2 = off_ray2, best = j, found = true;
        }
      }
      p.found = found;
      if (!found) continue;
      p.best_row = static_cast<int>(best / static_cast<std::size_t>(prev_.width));
      p.best_col = static_cast<int>(best % static_cast<std::size_t>(prev_.width));
      p.best = best;
      normals_.prefetch(p.best_row, p.best_col);
    }
    for (std::size_t i = 0; i < m; ++i) {
      const Pending& p = pending_[i];
      if (!p.found) continue;
      const Eigen::Vector3f* nrm = normals_.at(p.best_row, p.best_col);
      if (!nrm) continue;
      // Where the four pixels around the projection continue one surface, q is their bilinear
      // interpolation at the projected position instead of the pixel's own point. Why: the
      // normals are noisy, and with q a pixel centre the residual n . (s - q) contains
      // dn . (tangential offset s - q), whose gradient pulls every sample towards its pixel
      // centre, i.e. the estimate towards the motion that maps the pixel grid onto itself (no
      // motion). On a plane the interpolated point lies on the plane near the ray of s.
      Eigen::Vector3f q = prev_.point(p.best);
      interpolate_at(p.row_f, p.col_f, q);
      associations_.push_back({p.sample, q, *nrm});
    }
  }
}

void PointToPlaneSolver::prefetch_window(int row, int col, double row_f, double col_f) const {
  // The window's points and validity (the rows of the window; one or two lines each) ...
  const int wr = options_.window_rows, wc = options_.window_cols;
  for (int r = std::max(0, row - wr); r <= std::min(prev_.height - 1, row + wr); ++r) {
    const std::size_t a = prev_.index(r, prev_.wrap_col(col - wc)), b = prev_.index(r, prev_.wrap_col(col + wc));
    __builtin_prefetch(prev_.xyz_m + 3 * a);
    __builtin_prefetch(prev_.xyz_m + 3 * b + 2);
    __builtin_prefetch(prev_.valid + a);
    __builtin_prefetch(prev_.valid + b);
  }
  // ... and the interpolation's 2x2 pixels (ranges and points of the second row).
  const int r0 = static_cast<int>(std::floor(row_f));
  const int c0 = static_cast<int>(std::floor(col_f));
  if (r0 < 0 || r0 + 1 >= prev_.height) return;
  for (int r = r0; r <= r0 + 1; ++r) {
    const std::size_t a = prev_.index(r, prev_.wrap_col(c0)), b = prev_.index(r, prev_.wrap_col(c0 + 1));
    if (prev_.range_m) {
      __builtin_prefetch(prev_.range_m + a);
      __builtin_prefetch(prev_.range_m + b);
    }
    if (r != row) {
      __builtin_prefetch(prev_.xyz_m + 3 * a);
      __builtin_prefetch(prev_.xyz_m + 3 * b + 2);
      __builtin_prefetch(prev_.valid + a);
      __builtin_prefetch(prev_.valid + b);
    }
  }
  normals_.prefetch_state(row, col);
}

bool PointToPlaneSolver::interpolate_at(double row_f, double col_f, Eigen::Vector3f& q) const {
  const int r0 = static_cast<int>(std::floor(row_f));
  const int c0 = static_cast<int>(std::floor(col_f));
  if (r0 < 0 || r0 + 1 >= prev_.height) return false;
  const float fr = static_cast<float>(row_f - r0), fc = static_cast<float>(col_f - c0);
  const std::size_t i00 = prev_.index(r0, prev_.wrap_col(c0)), i01 = prev_.index(r0, prev_.wrap_col(c0 + 1));
  const std::size_t i10 = prev_.index(r0 + 1, prev_.wrap_col(c0)), i11 = prev_.index(r0 + 1, prev_.wrap_col(c0 + 1));
  if (!prev_.is_valid(i00) || !prev_.is_valid(i01) || !prev_.is_valid(i10) || !prev_.is_valid(i11)) return false;
  const float r00 = prev_.range(i00), r01 = prev_.range(i01), r10 = prev_.range(i10), r11 = prev_.range(i11);
  const float lo = std::min({r00, r01, r10, r11}), hi = std::max({r00, r01, r10, r11});
  if (hi - lo > options_.normals.max_depth_jump_fraction * lo) return false;
  q = (1 - fr) * ((1 - fc) * prev_.point(i00) + fc * prev_.point(i01)) + fr * ((1 - fc) * prev_.point(i10) + fc * prev_.point(i11));
  return true;
}

void PointToPlaneSolver::accumulate_dense(const RigidMotion& T, double scale_m, NormalEquations& ne, bool curvature) const {
  const double inlier_gate_m = 3.0 * options_.kernel_scale_end_m;
  const bool ct = continuous_time();
  // Continuous time: the sweep block of a residual's Jacobian is tau * C u, with u = (s x n, n)
  // the pose block and C = [R^T, -R^T [t]x; 0, R^T] (exact but for the sweep's own linear
  // displacement, a centimetre against metres of lever arm). So H only needs the moments
  // sum w tau^k u u^T (k = 0, 1, 2), accumulated per firing-time bin (21 products a residual
  // instead of 78); the gradient uses each residual's own Jacobian, so the fixed point does not
  // depend on the binning.
  constexpr int kBins = 32;
  const double duration_s = ct ? std::max(cur_sweep_->duration_s(), 1e-6) : 1.0;
  std::array<Eigen::Matrix<double, 6, 6>, kBins> H_bin;
  for (auto& Hb : H_bin) Hb.setZero();
  Vector6d u;
  for (const Association& a : associations_) {
    const Eigen::Vector3d p = sample_point(a.sample);
    const Eigen::Vector3d s = T.apply(p);
    const Eigen::Vector3d n_prev = a.n_prev.cast<double>(), q_prev_m = a.q_prev_m.cast<double>();
    const double r = n_prev.dot(s - q_prev_m);  // point-to-plane residual, metres
    const double w = curvature ? dense_curvature(options_.kernel, r, scale_m) : dense_weight(options_.kernel, r, scale_m);
    // d r / d xi for T <- Exp(xi) T: u = (l x n, n), with the lever arm l at the midpoint of s and
    // q rather than at s. Why: s and q each carry their scan's range noise e d along the ray; at s
    // the Jacobian would hold the noise of the residual it multiplies, and E[(e d x n)(n . e d)] =
    // sigma^2 (d x n)(n . d) does not average out once weighted by the firing time (a sweep-rate
    // bias, and the pose pivots against it; ACCURACY.md problem 13). At the midpoint the two scans'
    // terms cancel; at convergence s ~ q, so the step is the same Gauss-Newton step.
    const Eigen::Vector3d lever_prev_m = 0.5 * (s + q_prev_m);
    u.head<3>() = lever_prev_m.cross(n_prev);
    u.tail<3>() = n_prev;
    int bin = 0;
    if (ct) {
      const std::size_t column = sample_column_[a.sample];
      const double tau = cur_sweep_->tau_s(column);
      bin = std::clamp(static_cast<int>(tau / duration_s * kBins), 0, kBins - 1);
      // Sweep block: tau (l x R^T n, R^T n), l the lever arm in the current frame (the same
      // midpoint) without the sweep's own linear displacement.
      const Eigen::Vector3d n_cur = T.R_prev_cur.transpose() * n_prev;
      const Eigen::Vector3d lever_cur_m = T.R_prev_cur.transpose() * (lever_prev_m - T.t_prev_cur) -
                                          cur_sweep_->linear_part_of_column(column);
      ne.g.segment<3>(6).noalias() += (w * r * tau) * lever_cur_m.cross(n_cur);
      ne.g.segment<3>(9).noalias() += (w * r * tau) * n_cur;
    }
    Eigen::Matrix<double, 6, 6>& Hb = H_bin[static_cast<std::size_t>(bin)];
    for (int i = 0; i < 6; ++i) {  // upper triangle only
      const double wi = w * u[i];
      for (int j = i; j < 6; ++j) Hb(i, j) += wi * u[j];
    }
    ne.g.head<6>().noalias() += (w * r) * u;
    ne.weight_sum += w;
    ++ne.dense;
    if (std::abs(r) <= inlier_gate_m) {
      ++ne.inliers;
      ne.inlier_sq_sum_m2 += r * r;
    }
  }
  Matrix6d H0 = Matrix6d::Zero(), H1 = Matrix6d::Zero(), H2 = Matrix6d::Zero();
  for (int b = 0; b < kBins; ++b) {
    const Matrix6d Hb = H_bin[static_cast<std::size_t>(b)].selfadjointView<Eigen::Upper>();
    const double tau_b = (b + 0.5) * duration_s / kBins;
    H0 += Hb;
    H1 += tau_b * Hb;
    H2 += (tau_b * tau_b) * Hb;
    if (ct) {
      const double bend_s2 = 0.5 * tau_b * (tau_b - duration_s);
      ne.H_bend += bend_s2 * Hb;
      ne.H_tau_bend += (tau_b * bend_s2) * Hb;
    }
  }
  // ne.H is read through its upper triangle; write the full blocks (symmetric).
  ne.H.topLeftCorner<6, 6>() += H0;
  if (!ct) return;
  Matrix6d C = Matrix6d::Zero();
  const Eigen::Matrix3d Rt = T.R_prev_cur.transpose();
  C.topLeftCorner<3, 3>() = Rt;
  C.topRightCorner<3, 3>() = -Rt * skew(T.t_prev_cur);
  C.bottomRightCorner<3, 3>() = Rt;
  ne.C = C;
  const Matrix6d H_uv = H1 * C.transpose();
  ne.H.block<6, 6>(0, 6) += H_uv;
  ne.H.block<6, 6>(6, 0) += H_uv.transpose();
  ne.H.block<6, 6>(6, 6) += C * H2 * C.transpose();
}

void PointToPlaneSolver::accumulate_features(const FeatureTerms& features, const RigidMotion& T,
                                             NormalEquations& ne) const {
  if (!(options_.feature_weight > 0.0)) return;
  const bool ct = continuous_time() && features.time_cur_s.size() == features.pairs.size();
  Eigen::Matrix<double, 3, kDim> J = Eigen::Matrix<double, 3, kDim>::Zero();
  const int dim = ct ? kDim : 6;
  for (const uint32_t i : features.indices) {
    const double w_pair = options_.use_feature_weights ? features.pairs.weight_of(i) : 1.0;
    if (!(w_pair > 0.0) || !std::isfinite(w_pair)) continue;
    const double tau = ct ? features.time_cur_s[i] : 0.0;
    // redo_at(p, tau) with the column it picks for tau looked up once per solve (feature_column_).
    const Eigen::Vector3d p = ct ? cur_sweep_->redo(features.pairs.p_cur_m[i], feature_column_[i]) : features.pairs.p_cur_m[i];
    const Eigen::Vector3d s = T.apply(p);
    const Eigen::Vector3d e = s - features.pairs.p_prev_m[i];  // point-to-point residual
    if (!e.allFinite()) continue;
    const double norm = e.norm();
    const double k = options_.feature_kernel_scale_m;
    const double w = options_.feature_weight * w_pair * (norm <= k ? 1.0 : k / norm);  // Huber IRLS
    // d e / d xi = [-[s]x, I, -tau R [q]x, tau R].
    J.leftCols<3>() = -skew(s);
    J.middleCols<3>(3).setIdentity();
    if (ct) {
      J.middleCols<3>(6) = -tau * T.R_prev_cur * skew(p - cur_sweep_->linear_part(tau));
      J.middleCols<3>(9) = tau * T.R_prev_cur;
    }
    // w J^T J into the upper triangle (all that solve_step reads); without continuous time the
    // sweep columns of J are zero and add nothing.
    for (int a = 0; a < dim; ++a) {
      const double wa0 = w * J(0, a), wa1 = w * J(1, a), wa2 = w * J(2, a);
      for (int b = a; b < dim; ++b) ne.H(a, b) += wa0 * J(0, b) + wa1 * J(1, b) + wa2 * J(2, b);
    }
    ne.g.noalias() += w * J.transpose() * e;
    ne.weight_sum += 3.0 * w;
    ++ne.features;
  }
}

PointToPlaneSolver::VectorNd PointToPlaneSolver::state_scale() const {
  // Units: rotations times the lever arm are metres; a velocity correction times the RMS firing
  // time (~ sweep / sqrt(3)) is a displacement too. Normalised by the weight, the eigenvalues
  // are comparable between scans (1/3 per axis for isotropic normals).
  const double tau_rms_s = 0.1 / std::sqrt(3.0);
  VectorNd S;
  S << Eigen::Vector3d::Constant(1.0 / lever_arm_m_), Eigen::Vector3d::Ones(),
      Eigen::Vector3d::Constant(1.0 / (lever_arm_m_ * tau_rms_s)), Eigen::Vector3d::Constant(1.0 / tau_rms_s);
  return S;
}

std::pair<double, double> PointToPlaneSolver::sweep_prior_precision() const {
  return {std::pow(options_.kernel_scale_end_m / options_.sweep_prior_angular_rad_per_s, 2),
          std::pow(options_.kernel_scale_end_m / options_.sweep_prior_linear_m_per_s, 2)};
}

void PointToPlaneSolver::with_sweep_prior(const NormalEquations& ne, MatrixNd& H, VectorNd& g) const {
  H = ne.H.selfadjointView<Eigen::Upper>();
  g = ne.g;
  if (!continuous_time()) return;
  // Prior pulling the correction to its current value's zero: one residual of the end kernel
  // scale per prior sigma (H += (sigma_r / sigma_prior)^2 I, g += same * correction).
  const auto [pa, pl] = sweep_prior_precision();
  for (int k = 0; k < 3; ++k) {
    H(6 + k, 6 + k) += pa;
    H(9 + k, 9 + k) += pl;
    g[6 + k] += pa * cur_sweep_->angular_correction()[k];
    g[9 + k] += pl * cur_sweep_->linear_correction()[k];
  }
}

PointToPlaneSolver::DeskewResponse PointToPlaneSolver::deskew_response(const NormalEquations& ne) const {
  DeskewResponse response = DeskewResponse::Zero();
  MatrixNd H;
  VectorNd g;
  with_sweep_prior(ne, H, g);
  if (!(ne.weight_sum > 0.0) || !H.allFinite()) return response;
  const VectorNd S = state_scale();
  const Eigen::SelfAdjointEigenSolver<MatrixNd> eig(S.asDiagonal() * H * S.asDiagonal() / ne.weight_sum);
  if (eig.info() != Eigen::Success || !(eig.eigenvalues()[kDim - 1] > 0.0)) return response;
  // The inverse on the directions solve_step updates (the others stay at the seed, so they do
  // not respond either).
  MatrixNd H_inv = MatrixNd::Zero();
  const double lambda_max = eig.eigenvalues()[kDim - 1];
  for (int k = 0; k < kDim; ++k) {
    const double lambda = eig.eigenvalues()[k];
    if (lambda < options_.degenerate_eigenvalue_ratio * lambda_max) continue;
    H_inv.noalias() += (1.0 / lambda) * eig.eigenvectors().col(k) * eig.eigenvectors().col(k).transpose();
  }
  H_inv = S.asDiagonal() * H_inv * S.asDiagonal() / ne.weight_sum;
  // A change bends the point fired at tau by b(tau) (dw x p + dv). Bending the current scan moves
  // every residual by b (C u)^T d_cur, the previous scan's points (the ones associated were fired
  // at about the same tau) by -b u^T d_prev; the gradient sum w J r, J = (u, tau C u), moves by
  // G d, and the solution by -H^-1 G d. The features (a small weight) are left out of G.
  Eigen::Matrix<double, 12, 12> G;
  const Matrix6d& C = ne.C;
  G.block<6, 6>(0, 0) = -ne.H_bend;
  G.block<6, 6>(0, 6) = ne.H_bend * C.transpose();
  G.block<6, 6>(6, 0) = -C * ne.H_tau_bend;
  G.block<6, 6>(6, 6) = C * ne.H_tau_bend * C.transpose();
  response.leftCols<12>() = -H_inv * G;
  // Moving the guess the correction is relative to (the prior's centre) by d moves the prior's
  // gradient by -P d, and the solution by H^-1 P d; the points are redone from the same deskew.
  const auto [pa, pl] = sweep_prior_precision();
  Vector6d P;
  P << Eigen::Vector3d::Constant(pa), Eigen::Vector3d::Constant(pl);
  response.rightCols<6>() = H_inv.rightCols<6>() * P.asDiagonal();
  return response.allFinite() ? response : DeskewResponse::Zero();
}

PointToPlaneSolver::Step PointToPlaneSolver::solve_step(const NormalEquations& ne) const {
  Step step;
  const bool ct = continuous_time();
  const VectorNd S = state_scale();
  MatrixNd H;
  VectorNd g;
  with_sweep_prior(ne, H, g);
  if (!(ne.weight_sum > 0.0) || !H.allFinite() || !g.allFinite()) return step;
  const int dim = ct ? kDim : 6;
  const MatrixX12 Hs = S.head(dim).asDiagonal() * H.topLeftCorner(dim, dim) * S.head(dim).asDiagonal() / ne.weight_sum;
  const VectorX12 gs = S.head(dim).asDiagonal() * g.head(dim) / ne.weight_sum;
  // Condition of the pose block alone (what `condition` reports).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> pose_eig(Hs.topLeftCorner<6, 6>(), Eigen::EigenvaluesOnly);
  if (pose_eig.info() == Eigen::Success && pose_eig.eigenvalues()[5] > 0.0)
    step.condition = std::clamp(pose_eig.eigenvalues()[0] / pose_eig.eigenvalues()[5], 0.0, 1.0);
  const Eigen::SelfAdjointEigenSolver<MatrixX12> eig(Hs);
  if (eig.info() != Eigen::Success) return step;
  const auto& lambda = eig.eigenvalues();  // ascending
  const double lambda_max = lambda[dim - 1];
  if (!(lambda_max > 0.0)) return step;
  step.weakest_ratio = std::max(0.0, lambda[0] / lambda_max);
  // Gauss-Newton step restricted to the well-observed eigen-directions (solution remapping).
  VectorX12 xs = VectorX12::Zero(dim);
  for (int k = 0; k < dim; ++k) {
    if (lambda[k] < options_.degenerate_eigenvalue_ratio * lambda_max) {
      ++step.degenerate;
      continue;
    }
    const VectorX12 v = eig.eigenvectors().col(k);
    xs -= (v.dot(gs) / lambda[k]) * v;
  }
  step.xi.head(dim) = S.head(dim).asDiagonal() * xs;
  step.finite = step.xi.allFinite();
  return step;
}

DenseResult PointToPlaneSolver::solve(const OrganizedCloud& prev, const OrganizedCloud& cur, const FeatureTerms& features,
                                      const RigidMotion& seed, const SweepUndo* prev_sweep, CurrentSweep* cur_sweep) {
  DenseResult result;
  result.T_prev_cur = seed;
  prev_sweep_ = prev_sweep;
  cur_sweep_ = cur_sweep;
  if (continuous_time()) cur_sweep_->set_correction(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  if (!prev.usable() || !cur.usable()) {
    result.failure = "no organized scans";
    return result;
  }
  if (!beams_.fit(prev, 16, prev_sweep)) {
    result.failure = "too few returns to model the previous scan's beams";
    return result;
  }
  prev_ = prev;
  normals_.reset(prev, options_.normals);
  select_dense_samples(cur, options_.samples, samples_);
  sample_column_.clear();
  if (continuous_time())
    for (const DenseSample& d : samples_) sample_column_.push_back(static_cast<uint32_t>(cur_sweep_->column(d.row, d.col)));
  if (samples_.size() < options_.min_associations) {
    result.failure = format_failure("%.0f usable pixels in the current scan, %.0f needed",
                                    static_cast<double>(samples_.size()), static_cast<double>(options_.min_associations));
    return result;
  }
  feature_column_.clear();
  if (continuous_time() && features.time_cur_s.size() == features.pairs.size()) {
    feature_column_.assign(features.pairs.size(), 0);
    for (const uint32_t i : features.indices)
      feature_column_[i] = static_cast<uint32_t>(cur_sweep_->nearest_column(features.time_cur_s[i]));
  }
  double sq_range = 0.0;
  for (const DenseSample& d : samples_) sq_range += d.p_m.squaredNorm();
  lever_arm_m_ = std::max(1.0, std::sqrt(sq_range / static_cast<double>(samples_.size())));

  RigidMotion T = seed;
  double scale_m = std::max(options_.kernel_scale_start_m, options_.kernel_scale_end_m);
  NormalEquations ne;
  Step step;
  int associated_stride = 0, association_passes = 0;
  double last_scale_m = scale_m;  // the kernel scale of the last accumulation
  bool reassociate = true;
  for (int it = 0; it < options_.max_iterations; ++it) {
    // While the kernel is still wide the iterations only bring the estimate near: an eighth of
    // the samples does that. Once a step is below a tenth of a pixel's footprint at 10 m the
    // associations no longer change and are kept (inner Gauss-Newton iterations).
    const int stride = scale_m > 2.0 * options_.kernel_scale_end_m ? kCoarseStride : 1;
    if (reassociate || stride != associated_stride) {
      associate(T, stride);
      associated_stride = stride;
    }
    ne = NormalEquations{};
    accumulate_dense(T, scale_m, ne);
    last_scale_m = scale_m;
    const std::size_t needed = options_.min_associations / static_cast<std::size_t>(stride);
    if (ne.dense < needed) {
      result.failure = format_failure("%.0f dense associations, %.0f needed", static_cast<double>(ne.dense),
                                      static_cast<double>(needed));
      return result;
    }
    accumulate_features(features, T, ne);
    step = solve_step(ne);
    if (!step.finite) {
      result.failure = "the normal equations are not finite";
      return result;
    }
    T = geometry::apply_left_increment(T, step.xi.head<6>());
    if (continuous_time())
      cur_sweep_->set_correction(cur_sweep_->angular_correction() + step.xi.segment<3>(6),
                                 cur_sweep_->linear_correction() + step.xi.segment<3>(9));
    result.iterations = it + 1;
    // A velocity correction moves a point by tau times it: half a sweep's worth on average.
    const double step_rotation_rad = step.xi.head<3>().norm() + kMeanFiringTimeS * step.xi.segment<3>(6).norm();
    const double step_translation_m = step.xi.segment<3>(3).norm() + kMeanFiringTimeS * step.xi.segment<3>(9).norm();
    reassociate = step_translation_m + lever_arm_m_ * step_rotation_rad > kReassociateStepM &&
                  ++association_passes < kMaxAssociationPasses;
    const bool at_end_scale = scale_m <= options_.kernel_scale_end_m;
    if (at_end_scale && stride == 1 && step_rotation_rad < options_.convergence_rotation_rad &&
        step_translation_m < options_.convergence_translation_m)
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
  result.weakest_eigenvalue_ratio = step.weakest_ratio;
  if (continuous_time()) {
    result.has_sweep_velocity = true;
    result.angular_correction_rad_per_s = cur_sweep_->angular_correction();
    result.linear_correction_m_per_s = cur_sweep_->linear_correction();
    // The response of the robust estimate: the Hessian of its cost at the solution (rho''
    // weights) over the associations of the last iteration.
    NormalEquations curvature;
    accumulate_dense(T, last_scale_m, curvature, true);
    accumulate_features(features, T, curvature);
    result.deskew_response = deskew_response(curvature);
    result.has_deskew_response = !result.deskew_response.isZero(0.0);  // zero: it could not be computed
  }
  return result;
}

}  // namespace lvo::p2plane
