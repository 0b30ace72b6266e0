#include "lvo/p2plane/sweep_timing.hpp"

#include <algorithm>

namespace lvo::p2plane {

bool SweepMotion::read(const double velocity[6], const double change[6]) {
  if (velocity == nullptr) return false;
  angular_rad_per_s = Eigen::Vector3d(velocity[0], velocity[1], velocity[2]);
  linear_m_per_s = Eigen::Vector3d(velocity[3], velocity[4], velocity[5]);
  angular_change_rad_per_s2 = change ? Eigen::Vector3d(change[0], change[1], change[2]) : Eigen::Vector3d::Zero();
  linear_change_m_per_s2 = change ? Eigen::Vector3d(change[3], change[4], change[5]) : Eigen::Vector3d::Zero();
  return angular_rad_per_s.allFinite() && linear_m_per_s.allFinite() && angular_change_rad_per_s2.allFinite() &&
         linear_change_m_per_s2.allFinite();
}

bool SweepMotion::is_zero() const {
  return angular_rad_per_s.isZero(0.0) && linear_m_per_s.isZero(0.0) && angular_change_rad_per_s2.isZero(0.0) &&
         linear_change_m_per_s2.isZero(0.0);
}

bool SweepTiming::set(const int64_t* column_timestamp_ns, const int32_t* pixel_shift_by_row, int height, int width) {
  if (column_timestamp_ns == nullptr || height <= 0 || width <= 0) return false;
  width_ = width;
  shift_.assign(static_cast<std::size_t>(height), 0);
  if (pixel_shift_by_row)
    for (int r = 0; r < height; ++r) shift_[static_cast<std::size_t>(r)] = pixel_shift_by_row[r];
  tau_s_.resize(static_cast<std::size_t>(width));
  for (int m = 0; m < width; ++m)
    tau_s_[static_cast<std::size_t>(m)] = static_cast<double>(column_timestamp_ns[m] - column_timestamp_ns[0]) * 1e-9;
  duration_s_ = *std::max_element(tau_s_.begin(), tau_s_.end());
  return true;
}

}  // namespace lvo::p2plane
