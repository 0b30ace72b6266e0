#include "lvo/p2plane/sweep_undo.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace lvo::p2plane {

void SweepUndo::set(const double velocity[6], const double change[6], const int64_t* column_timestamp_ns,
                    const int32_t* pixel_shift_by_row, int height, int width) {
  active_ = false;
  if (velocity == nullptr || column_timestamp_ns == nullptr || height <= 0 || width <= 0) return;
  const Eigen::Vector3d angular(velocity[0], velocity[1], velocity[2]), linear(velocity[3], velocity[4], velocity[5]);
  Eigen::Vector3d angular_change = Eigen::Vector3d::Zero(), linear_change = Eigen::Vector3d::Zero();
  if (change) {
    angular_change = Eigen::Vector3d(change[0], change[1], change[2]);
    linear_change = Eigen::Vector3d(change[3], change[4], change[5]);
  }
  if (!angular.allFinite() || !linear.allFinite() || !angular_change.allFinite() || !linear_change.allFinite()) return;
  if (angular.norm() == 0.0 && linear.norm() == 0.0 && angular_change.norm() == 0.0 && linear_change.norm() == 0.0) return;
  width_ = width;
  shift_.assign(static_cast<std::size_t>(height), 0);
  if (pixel_shift_by_row)
    for (int r = 0; r < height; ++r) shift_[static_cast<std::size_t>(r)] = pixel_shift_by_row[r];
  R_scan_column_.resize(static_cast<std::size_t>(width));
  t_scan_column_.resize(static_cast<std::size_t>(width));
  // tau from the column-0 (measurement id 0) timestamp: the scan time the host deskews to.
  const int64_t t0_ns = column_timestamp_ns[0];
  const double sweep_s = static_cast<double>(*std::max_element(column_timestamp_ns, column_timestamp_ns + width) - t0_ns) * 1e-9;
  for (int m = 0; m < width; ++m) {
    const double tau_s = static_cast<double>(column_timestamp_ns[m] - t0_ns) * 1e-9;
    const double bend_s2 = 0.5 * tau_s * (tau_s - sweep_s);
    const Eigen::Vector3d rotvec = angular * tau_s + angular_change * bend_s2;
    const double angle = rotvec.norm();
    const Eigen::Matrix3d R =
        angle > 1e-12 ? Eigen::AngleAxisd(angle, rotvec / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
    R_scan_column_[static_cast<std::size_t>(m)] = R.cast<float>();
    t_scan_column_[static_cast<std::size_t>(m)] = (linear * tau_s + linear_change * bend_s2).cast<float>();
  }
  active_ = true;
}

}  // namespace lvo::p2plane
