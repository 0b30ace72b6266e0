#include "lvo/eval/alignment.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "lvo/errors.hpp"

namespace lvo::eval {

const char* align_mode_name(AlignMode mode) {
  switch (mode) {
    case AlignMode::None: return "none";
    case AlignMode::Origin: return "origin";
    case AlignMode::SE3: return "se3";
    case AlignMode::Sim3: return "sim3";
  }
  return "?";
}

AlignMode parse_align_mode(const std::string& word) {
  for (AlignMode m : {AlignMode::None, AlignMode::Origin, AlignMode::SE3, AlignMode::Sim3})
    if (word == align_mode_name(m)) return m;
  throw ConfigError("unknown alignment '" + word + "' (none|origin|se3|sim3)");
}

// Umeyama, "Least-squares estimation of transformation parameters between two point patterns",
// PAMI 1991: Sigma = (1/n) sum (dst_i - mu_d)(src_i - mu_s)^T = U D V^T (eq. 38),
// R = U S V^T with S = diag(1, 1, det(U)det(V)) (eq. 39/43), c = tr(D S) / sigma_src^2 (eq. 42),
// t = mu_d - c R mu_s (eq. 41).
Alignment umeyama_alignment(const Eigen::Matrix3Xd& src_m, const Eigen::Matrix3Xd& dst_m, bool with_scale) {
  const Eigen::Index n = src_m.cols();
  if (n < 2 || dst_m.cols() != n) throw InputError("alignment needs at least 2 corresponding positions");
  const Eigen::Vector3d mu_src = src_m.rowwise().mean(), mu_dst = dst_m.rowwise().mean();
  const Eigen::Matrix3Xd src_c = src_m.colwise() - mu_src, dst_c = dst_m.colwise() - mu_dst;
  const Eigen::Matrix3d sigma = dst_c * src_c.transpose() / static_cast<double>(n);
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d s = Eigen::Vector3d::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) s(2) = -1;  // a reflection otherwise
  Alignment a;
  a.R_gt_est = svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
  const double var_src = src_c.squaredNorm() / static_cast<double>(n);
  a.scale = with_scale && var_src > 0 ? svd.singularValues().dot(s) / var_src : 1.0;
  a.t_gt_est_m = mu_dst - a.scale * a.R_gt_est * mu_src;
  a.num_poses_used = static_cast<size_t>(n);
  return a;
}

namespace {

/// Ratio of the second to the first principal variance of the positions (0 when all coincide).
double collinearity_ratio(const Eigen::Matrix3Xd& p_m) {
  const Eigen::Matrix3Xd centered = p_m.colwise() - p_m.rowwise().mean();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(centered * centered.transpose());
  const Eigen::Vector3d s = svd.singularValues();
  return s(0) > 0 ? s(1) / s(0) : 0.0;
}

/// Positions cannot fix the rotation: take it from the orientations (chordal L2 mean of the
/// per-pose rotations R(Q_i) R(P_i)^T, projected onto SO(3)), then scale and translation.
Alignment orientation_alignment(const std::vector<Eigen::Matrix4d>& T_world_gt, const std::vector<Eigen::Matrix4d>& T_world_est,
                                const Eigen::Matrix3Xd& src_m, const Eigen::Matrix3Xd& dst_m, bool with_scale) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (Eigen::Index i = 0; i < src_m.cols(); ++i)
    sum += T_world_gt[static_cast<size_t>(i)].topLeftCorner<3, 3>() *
           T_world_est[static_cast<size_t>(i)].topLeftCorner<3, 3>().transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d s = Eigen::Vector3d::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) s(2) = -1;
  Alignment a;
  a.R_gt_est = svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
  const Eigen::Vector3d mu_src = src_m.rowwise().mean(), mu_dst = dst_m.rowwise().mean();
  const double spread_src = (src_m.colwise() - mu_src).squaredNorm(), spread_dst = (dst_m.colwise() - mu_dst).squaredNorm();
  a.scale = with_scale && spread_src > 0 ? std::sqrt(spread_dst / spread_src) : 1.0;
  a.t_gt_est_m = mu_dst - a.scale * a.R_gt_est * mu_src;
  a.num_poses_used = static_cast<size_t>(src_m.cols());
  a.degenerate_positions = true;
  return a;
}

}  // namespace

Alignment align_trajectory(const std::vector<Eigen::Matrix4d>& T_world_gt, const std::vector<Eigen::Matrix4d>& T_world_est,
                           AlignMode mode, size_t n_to_align) {
  const size_t n = n_to_align > 0 ? std::min(n_to_align, T_world_gt.size()) : T_world_gt.size();
  Alignment a;
  if (mode == AlignMode::None || n == 0) {
    a.mode = AlignMode::None;
    return a;
  }
  if (mode == AlignMode::Origin) {
    const Eigen::Matrix4d T_gt_est = T_world_gt.front() * T_world_est.front().inverse();
    a.R_gt_est = T_gt_est.topLeftCorner<3, 3>();
    a.t_gt_est_m = T_gt_est.topRightCorner<3, 1>();
    a.num_poses_used = 1;
  } else {
    Eigen::Matrix3Xd src(3, static_cast<Eigen::Index>(n)), dst(3, static_cast<Eigen::Index>(n));
    for (size_t i = 0; i < n; ++i) {
      src.col(static_cast<Eigen::Index>(i)) = T_world_est[i].topRightCorner<3, 1>();
      dst.col(static_cast<Eigen::Index>(i)) = T_world_gt[i].topRightCorner<3, 1>();
    }
    a = collinearity_ratio(src) < kCollinearVarianceRatio
            ? orientation_alignment(T_world_gt, T_world_est, src, dst, mode == AlignMode::Sim3)
            : umeyama_alignment(src, dst, mode == AlignMode::Sim3);
  }
  a.mode = mode;
  return a;
}

std::vector<Eigen::Matrix4d> apply_alignment(const Alignment& alignment, const std::vector<Eigen::Matrix4d>& T_world_est) {
  std::vector<Eigen::Matrix4d> out;
  out.reserve(T_world_est.size());
  for (const Eigen::Matrix4d& T : T_world_est) {
    Eigen::Matrix4d A = Eigen::Matrix4d::Identity();
    A.topLeftCorner<3, 3>() = alignment.R_gt_est * T.topLeftCorner<3, 3>();
    A.topRightCorner<3, 1>() = alignment.scale * alignment.R_gt_est * T.topRightCorner<3, 1>() + alignment.t_gt_est_m;
    out.push_back(A);
  }
  return out;
}

}  // namespace lvo::eval
