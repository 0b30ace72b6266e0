#pragma once
// Rotation vectors (axis * angle, radians) to and from rotation matrices: the small-motion
// parametrisation the deskew, the anchoring and the motion model share.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace lvo {

/// Exp of a rotation vector; the identity below 1e-12 rad (no axis to normalise).
inline Eigen::Matrix3d rotation_of(const Eigen::Vector3d& rotation_vector_rad) {
  const double angle = rotation_vector_rad.norm();
  if (!(angle > 1e-12)) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, rotation_vector_rad / angle).toRotationMatrix();
}

/// Log of a rotation matrix as a rotation vector.
inline Eigen::Vector3d rotation_vector_of(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

}  // namespace lvo
