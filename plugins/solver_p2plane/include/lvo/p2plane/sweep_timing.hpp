#pragma once
// What the previous scan's undo (sweep_undo.hpp) and the current scan's redo (current_sweep.hpp)
// both need of a sweep: when each staggered column fired, which staggered column a destaggered
// pixel came from, and the host's deskew motion (abi.h deskew_velocity_* / deskew_change_*):
// the point fired tau s after the scan time was moved by the rotation vector
// angular * tau + angular_change * b and the translation linear * tau + linear_change * b,
// b = tau (tau - D) / 2, D the last column's firing time.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace lvo::p2plane {

struct SweepMotion {
  Eigen::Vector3d angular_rad_per_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear_m_per_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_change_rad_per_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear_change_m_per_s2 = Eigen::Vector3d::Zero();

  /// From the ABI arrays (angular, linear); `change` may be null (constant velocity). False if
  /// `velocity` is null or anything is not finite.
  bool read(const double velocity[6], const double change[6]);
  bool is_zero() const;
};

class SweepTiming {
 public:
  /// column_timestamp_ns: W entries by staggered column; pixel_shift_by_row: H entries or null
  /// (0). False (and unusable) without timestamps.
  bool set(const int64_t* column_timestamp_ns, const int32_t* pixel_shift_by_row, int height, int width);

  /// Staggered column of destaggered pixel (row, col).
  std::size_t column(int row, int col) const {
    int m = col - shift_[static_cast<std::size_t>(row)];
    // Within a turn either way (any in-range pixel and shift): one wrap instead of a division.
    if (m < 0) m += width_;
    else if (m >= width_) m -= width_;
    if (m < 0 || m >= width_) {  // far outside: the general remainder
      m %= width_;
      if (m < 0) m += width_;
    }
    return static_cast<std::size_t>(m);
  }
  /// Firing time of staggered column m, s after column 0 (the scan time the host deskews to).
  double tau_s(std::size_t m) const { return tau_s_[m]; }
  const std::vector<double>& tau_s_by_column() const { return tau_s_; }
  /// D: the last column's firing time.
  double duration_s() const { return duration_s_; }
  /// b(tau): how much a velocity change moves the point fired at tau (zero at both sweep ends).
  double bend_s2(double tau_s) const { return 0.5 * tau_s * (tau_s - duration_s_); }

 private:
  int width_ = 0;
  double duration_s_ = 0.0;
  std::vector<int> shift_;
  std::vector<double> tau_s_;
};

}  // namespace lvo::p2plane
