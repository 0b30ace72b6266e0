#pragma once
// Rigid motions and point-pair views shared by the geometry plugins. Plain Eigen, no ABI types.
//
// Frames: a correspondence pairs p_prev (a point in the previous scan's sensor frame) with p_cur
// (the same physical point in the current scan's sensor frame); the motion we estimate is
// T_prev_cur with p_prev = R_prev_cur * p_cur + t_prev_cur (abi.h convention).
#include <cstdint>
#include <span>

#include <Eigen/Core>

namespace lvo::geometry {

/// p_prev = R_prev_cur * p_cur + t_prev_cur.
struct RigidMotion {
  Eigen::Matrix3d R_prev_cur = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_prev_cur = Eigen::Vector3d::Zero();

  Eigen::Vector3d apply(const Eigen::Vector3d& p_cur) const { return R_prev_cur * p_cur + t_prev_cur; }
  /// Homogeneous 4x4 T_prev_cur.
  Eigen::Matrix4d matrix() const;
  /// From a homogeneous 4x4; the rotation block is re-orthonormalised (nearest rotation, SVD)
  /// because hints arrive as 16 doubles of unknown provenance.
  static RigidMotion from_matrix(const Eigen::Matrix4d& T_prev_cur);
};

/// Non-owning view of N correspondences. `weight` is empty (all 1) or has N entries >= 0.
struct PointPairs {
  std::span<const Eigen::Vector3d> p_prev_m;
  std::span<const Eigen::Vector3d> p_cur_m;
  std::span<const double> weight;

  std::size_t size() const { return p_cur_m.size(); }
  double weight_of(std::size_t i) const { return weight.empty() ? 1.0 : weight[i]; }
};

/// Index subset into a PointPairs (ascending is not required by the math).
using IndexSpan = std::span<const uint32_t>;

/// Rotation matrix of a rotation vector (axis * angle, rad).
Eigen::Matrix3d exp_so3(const Eigen::Vector3d& rotvec);

/// Exp(xi) * T for xi = (omega rad, upsilon m): R' = Exp(omega) R, t' = Exp(omega) t + upsilon
/// (the retraction of the left-perturbation Jacobians of the refinements).
RigidMotion apply_left_increment(const RigidMotion& T, const Eigen::Matrix<double, 6, 1>& xi);

/// Rotation angle of R_a^T R_b, radians (geodesic distance on SO(3)); for tests and diagnostics.
double rotation_angle_between(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b);

}  // namespace lvo::geometry
