#include "lvo/p2plane/sweep_undo.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace lvo::p2plane {

void SweepUndo::set(const double velocity[6], const int64_t* column_timestamp_ns, const int32_t* pixel_shift_by_row,
                    int height, int width) {
  active_ = false;
  if (velocity == nullptr || column_timestamp_ns == nullptr || height <= 0 || width <= 0) return;
  const Eigen::Vector3d angular(velocity[0], velocity[1], velocity[2]), linear(velocity[3], velocity[4], velocity[5]);
  if (!angular.allFinite() || !linear.allFinite() || (angular.norm() == 0.0 && linear.norm() == 0.0)) return;
  width_ = width;
  shift_.assign(static_cast<std::size_t>(height), 0);
  if (pixel_shift_by_row)
    for (int r = 0; r < height; ++r) shift_[static_cast<std::size_t>(r)] = pixel_shift_by_row[r];
  R_scan_column_.resize(static_cast<std::size_t>(width));
  t_scan_column_.resize(static_cast<std::size_t>(width));
  // tau from the column-0 (measurement id 0) timestamp: the scan time the host deskews to.
  const int64_t t0_ns = column_timestamp_ns[0];
  for (int m = 0; m < width; ++m) {
    const double tau_s = static_cast<double>(column_timestamp_ns[m] - t0_ns) * 1e-9;
    const Eigen::Vector3d rotvec = angular * tau_s;
    const double angle = rotvec.norm();
    const Eigen::Matrix3d R =
        angle > 1e-12 ? Eigen::AngleAxisd(angle, rotvec / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
    R_scan_column_[static_cast<std::size_t>(m)] = R.cast<float>();
    t_scan_column_[static_cast<std::size_t>(m)] = (linear * tau_s).cast<float>();
  }
  active_ = true;
}

}  // namespace lvo::p2plane
