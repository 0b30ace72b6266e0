#include "lvo/runner/motion_model.hpp"

#include <Eigen/Geometry>

#include "pipeline/rotation_vector.hpp"

namespace lvo {

void ConstantVelocity::update(const Eigen::Matrix4d& T_prev_cur, double dt_s) {
  if (!(dt_s > 0.0)) return;
  omega_rad_per_s_ = rotation_vector_of(T_prev_cur.topLeftCorner<3, 3>()) / dt_s;
  velocity_m_per_s_ = T_prev_cur.topRightCorner<3, 1>() / dt_s;
  has_velocity_ = true;
}

std::optional<Eigen::Matrix4d> ConstantVelocity::predict(double dt_s) const {
  if (!has_velocity_ || !(dt_s > 0.0)) return std::nullopt;
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = rotation_of(omega_rad_per_s_ * dt_s);
  T.topRightCorner<3, 1>() = velocity_m_per_s_ * dt_s;
  return T;
}

}  // namespace lvo
