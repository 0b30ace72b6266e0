#include "lvo/runner/motion_model.hpp"

#include <Eigen/Geometry>

namespace lvo {

void ConstantVelocity::update(const Eigen::Matrix4d& T_prev_cur, double dt_s) {
  if (!(dt_s > 0.0)) return;
  const Eigen::AngleAxisd aa(Eigen::Matrix3d(T_prev_cur.topLeftCorner<3, 3>()));
  omega_rad_per_s_ = aa.axis() * aa.angle() / dt_s;
  velocity_m_per_s_ = T_prev_cur.topRightCorner<3, 1>() / dt_s;
  has_velocity_ = true;
}

std::optional<Eigen::Matrix4d> ConstantVelocity::predict(double dt_s) const {
  if (!has_velocity_ || !(dt_s > 0.0)) return std::nullopt;
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  const Eigen::Vector3d rotvec = omega_rad_per_s_ * dt_s;
  const double angle = rotvec.norm();
  if (angle > 1e-12) T.topLeftCorner<3, 3>() = Eigen::AngleAxisd(angle, rotvec / angle).toRotationMatrix();
  T.topRightCorner<3, 1>() = velocity_m_per_s_ * dt_s;
  return T;
}

}  // namespace lvo
