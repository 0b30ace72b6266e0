#include "lvo/geometry/robust_refine.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace lvo::geometry {

namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

constexpr double kInitialDamping = 1e-4;  // lambda, relative to diag(H) (Marquardt scaling)
constexpr double kMaxDamping = 1e8;
constexpr double kNegligibleStep = 1e-12;  // |xi| (rad and m mixed; both ~metres at unit range)

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

double correspondence_weight(const PointPairs& pairs, uint32_t i, const RefineOptions& options) {
  return options.use_weights ? pairs.weight_of(i) : 1.0;
}

/// Normal equations of the IRLS-weighted linearisation at T. Left perturbation
/// T' = (Exp(w), v) * T: y = R p + t moves to Exp(w) y + v, so r(xi) ~ r + [y]x w - v and the
/// Jacobian of r w.r.t. xi = (w, v) is J = [ [y]x , -I ].
void build_normal_equations(const PointPairs& pairs, IndexSpan indices, const RigidMotion& T,
                            const RefineOptions& options, Matrix6d& H, Vector6d& g) {
  H.setZero();
  g.setZero();
  for (const uint32_t i : indices) {
    const double w_pair = correspondence_weight(pairs, i, options);
    if (!(w_pair > 0.0)) continue;
    const Eigen::Vector3d y = T.apply(pairs.p_cur_m[i]);
    const Eigen::Vector3d r = pairs.p_prev_m[i] - y;
    const double w = w_pair * irls_weight(options.kernel, options.kernel_scale_m, r.norm());
    Eigen::Matrix<double, 3, 6> J;
    J.leftCols<3>() = skew(y);
    J.rightCols<3>() = -Eigen::Matrix3d::Identity();
    H.noalias() += w * J.transpose() * J;
    g.noalias() += w * J.transpose() * r;
  }
}


}  // namespace

std::optional<RobustKernel> robust_kernel_from_string(std::string_view name) {
  if (name == "none") return RobustKernel::none;
  if (name == "huber") return RobustKernel::huber;
  if (name == "cauchy") return RobustKernel::cauchy;
  return std::nullopt;
}

double robust_cost(RobustKernel kernel, double scale_m, double s) {
  switch (kernel) {
    case RobustKernel::huber:
      return s <= scale_m ? 0.5 * s * s : scale_m * s - 0.5 * scale_m * scale_m;
    case RobustKernel::cauchy:
      return 0.5 * scale_m * scale_m * std::log1p((s * s) / (scale_m * scale_m));
    case RobustKernel::none:
      break;
  }
  return 0.5 * s * s;
}

double irls_weight(RobustKernel kernel, double scale_m, double s) {
  switch (kernel) {
    case RobustKernel::huber:
      return s <= scale_m ? 1.0 : scale_m / s;
    case RobustKernel::cauchy:
      return 1.0 / (1.0 + (s * s) / (scale_m * scale_m));
    case RobustKernel::none:
      break;
  }
  return 1.0;
}

double total_robust_cost(const PointPairs& pairs, IndexSpan indices, const RigidMotion& T_prev_cur,
                         const RefineOptions& options) {
  double cost = 0.0;
  for (const uint32_t i : indices) {
    const double w_pair = correspondence_weight(pairs, i, options);
    if (!(w_pair > 0.0)) continue;
    const double s = (pairs.p_prev_m[i] - T_prev_cur.apply(pairs.p_cur_m[i])).norm();
    cost += w_pair * robust_cost(options.kernel, options.kernel_scale_m, s);
  }
  return cost;
}

RigidMotion refine_levenberg_marquardt(const PointPairs& pairs, IndexSpan indices, const RigidMotion& initial,
                                       const RefineOptions& options, RefineReport* report) {
  RigidMotion T = initial;
  double cost = total_robust_cost(pairs, indices, T, options);
  RefineReport local;
  local.initial_cost = cost;
  double damping = kInitialDamping;
  Matrix6d H;
  Vector6d g;
  while (local.iterations < options.max_iterations && !local.converged) {
    build_normal_equations(pairs, indices, T, options, H, g);
    bool accepted = false;
    // Marquardt: (H + lambda diag(H)) xi = -g; raise lambda until the robust cost drops.
    while (!accepted && damping <= kMaxDamping) {
      Matrix6d A = H;
      A.diagonal() += damping * H.diagonal().cwiseMax(1e-12);
      const Vector6d xi = A.ldlt().solve(-g);
      if (!xi.allFinite()) break;
      if (xi.norm() < kNegligibleStep) break;
      const RigidMotion candidate = apply_left_increment(T, xi);
      const double candidate_cost = total_robust_cost(pairs, indices, candidate, options);
      if (candidate_cost < cost) {
        T = candidate;
        local.converged = (cost - candidate_cost) <= 1e-15 * cost;
        cost = candidate_cost;
        damping = std::max(damping * 0.1, 1e-12);
        accepted = true;
        ++local.iterations;
      } else {
        damping *= 10.0;
      }
    }
    if (!accepted) {
      // No damping gives descent: a minimum to working precision.
      local.converged = true;
      break;
    }
  }
  local.final_cost = cost;
  if (report) *report = local;
  return T;
}

}  // namespace lvo::geometry
