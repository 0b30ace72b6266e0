#include "lvo/geometry/rigid_motion.hpp"

#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

namespace lvo::geometry {

Eigen::Matrix4d RigidMotion::matrix() const {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R_prev_cur;
  T.topRightCorner<3, 1>() = t_prev_cur;
  return T;
}

RigidMotion RigidMotion::from_matrix(const Eigen::Matrix4d& T_prev_cur) {
  // Nearest rotation in the Frobenius sense: U diag(1, 1, det(U V^T)) V^T.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(T_prev_cur.topLeftCorner<3, 3>(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) S(2, 2) = -1.0;
  RigidMotion m;
  m.R_prev_cur = svd.matrixU() * S * svd.matrixV().transpose();
  m.t_prev_cur = T_prev_cur.topRightCorner<3, 1>();
  return m;
}

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& rotvec) {
  const double angle = rotvec.norm();
  return angle > 0.0 ? Eigen::AngleAxisd(angle, rotvec / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
}

RigidMotion apply_left_increment(const RigidMotion& T, const Eigen::Matrix<double, 6, 1>& xi) {
  const Eigen::Matrix3d dR = exp_so3(xi.head<3>());
  RigidMotion out;
  out.R_prev_cur = dR * T.R_prev_cur;
  out.t_prev_cur = dR * T.t_prev_cur + xi.tail<3>();
  return out;
}

double rotation_angle_between(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  // For D = R_a^T R_b: trace(D) = 1 + 2 cos(angle) and vee(D - D^T) = 2 sin(angle) axis.
  // atan2 of both keeps full precision at small angles, where acos of the trace alone loses
  // half the digits (tests compare rotations to 1e-9 rad).
  const Eigen::Matrix3d D = R_a.transpose() * R_b;
  const Eigen::Vector3d two_sin_axis(D(2, 1) - D(1, 2), D(0, 2) - D(2, 0), D(1, 0) - D(0, 1));
  return std::atan2(0.5 * two_sin_axis.norm(), 0.5 * (D.trace() - 1.0));
}

}  // namespace lvo::geometry
