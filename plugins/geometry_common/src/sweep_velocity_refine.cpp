#include "lvo/geometry/sweep_velocity_refine.hpp"

#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace lvo::geometry {

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}


}  // namespace

SweepRefineResult refine_with_sweep_velocity(const PointPairs& pairs, IndexSpan subset,
                                             std::span<const double> time_cur_s,
                                             const Eigen::Vector3d& applied_angular_rad_per_s,
                                             const Eigen::Vector3d& applied_linear_m_per_s, const RigidMotion& initial,
                                             const SweepRefineOptions& options) {
  // The points as measured (before the host's deskew), indexed like `subset`.
  std::vector<Eigen::Vector3d> p_raw(subset.size());
  for (std::size_t k = 0; k < subset.size(); ++k) {
    const double tau = time_cur_s[subset[k]];
    p_raw[k] = exp_so3(applied_angular_rad_per_s * tau).transpose() * (pairs.p_cur_m[subset[k]] - applied_linear_m_per_s * tau);
  }
  // Rotated part and full deskewed point under correction (omega, v).
  const auto deskew = [&](std::size_t k, const Eigen::Vector3d& omega, const Eigen::Vector3d& v, Eigen::Vector3d& rotated) {
    const double tau = time_cur_s[subset[k]];
    rotated = exp_so3((applied_angular_rad_per_s + omega) * tau) * p_raw[k];
    return Eigen::Vector3d(rotated + (applied_linear_m_per_s + v) * tau);
  };
  SweepRefineResult out;
  out.T_prev_cur = initial;
  Eigen::Vector3d omega = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
  const double inv_var_point = 1.0 / (options.point_sigma_m * options.point_sigma_m);
  const double prior_w_omega = 1.0 / (options.prior_sigma_angular_rad_per_s * options.prior_sigma_angular_rad_per_s);
  const double prior_w_v = 1.0 / (options.prior_sigma_linear_m_per_s * options.prior_sigma_linear_m_per_s);

  for (int it = 0; it < options.iterations; ++it) {
    Eigen::Matrix<double, 12, 12> H = Eigen::Matrix<double, 12, 12>::Zero();
    Eigen::Matrix<double, 12, 1> g = Eigen::Matrix<double, 12, 1>::Zero();
    const Eigen::Matrix3d& R = out.T_prev_cur.R_prev_cur;
    for (std::size_t k = 0; k < subset.size(); ++k) {
      const uint32_t i = subset[k];
      const double tau = time_cur_s[i];
      Eigen::Vector3d p;  // rotated part of the deskewed point
      const Eigen::Vector3d x = out.T_prev_cur.apply(deskew(k, omega, v, p));
      const Eigen::Vector3d r = pairs.p_prev_m[i] - x;
      const double norm = r.norm();
      const double huber = norm <= options.point_sigma_m ? 1.0 : options.point_sigma_m / norm;
      const double w = huber * inv_var_point * (options.use_weights ? pairs.weight_of(i) : 1.0);
      // r(eps, d) for T <- Exp(eps) T and the correction += d (first order):
      Eigen::Matrix<double, 3, 12> J;
      J.block<3, 3>(0, 0) = skew(x);                  // rotation of the step
      J.block<3, 3>(0, 3) = -Eigen::Matrix3d::Identity();  // translation of the step
      J.block<3, 3>(0, 6) = tau * R * skew(p);        // angular sweep correction
      J.block<3, 3>(0, 9) = -tau * R;                 // linear sweep correction
      H.noalias() += w * J.transpose() * J;
      g.noalias() += w * J.transpose() * r;
    }
    H.block<3, 3>(6, 6).diagonal().array() += prior_w_omega;
    H.block<3, 3>(9, 9).diagonal().array() += prior_w_v;
    g.segment<3>(6) += prior_w_omega * omega;
    g.segment<3>(9) += prior_w_v * v;
    const Eigen::Matrix<double, 12, 1> step = H.ldlt().solve(-g);
    if (!step.allFinite()) break;
    out.T_prev_cur = apply_left_increment(out.T_prev_cur, step.head<6>());
    omega += step.segment<3>(6);
    v += step.segment<3>(9);
    if (step.segment<3>(0).norm() < 1e-8 && step.segment<3>(3).norm() < 1e-7) break;
  }
  // Re-orthonormalise the accumulated rotation.
  out.T_prev_cur.R_prev_cur = Eigen::Quaterniond(out.T_prev_cur.R_prev_cur).normalized().toRotationMatrix();
  out.angular_correction_rad_per_s = omega;
  out.linear_correction_m_per_s = v;
  double sum = 0.0;
  for (std::size_t k = 0; k < subset.size(); ++k) {
    Eigen::Vector3d rotated;
    sum += (pairs.p_prev_m[subset[k]] - out.T_prev_cur.apply(deskew(k, omega, v, rotated))).squaredNorm();
  }
  out.rmse_m = subset.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(subset.size()));
  return out;
}

}  // namespace lvo::geometry
