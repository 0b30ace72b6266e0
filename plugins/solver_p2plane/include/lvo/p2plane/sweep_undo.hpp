#pragma once
// The host's motion deskew of the previous scan, undone for the association. Deskewed xyz are
// the geometry in the scan-time frame (what the residuals need), but the organized grid is the
// MEASUREMENT grid: a point lies on its pixel's ray only as fired. The host moved the point fired
// tau s after the scan time by p_d = Exp(angular * tau + angular_change * b) p + linear * tau +
// linear_change * b, b = tau (tau - D) / 2 (abi.h deskew_velocity_prev, deskew_change_prev);
// undoing that for the pixel's column maps a query back onto the grid.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace lvo::p2plane {

class SweepUndo {
 public:
  /// velocity = (angular rad/s, linear m/s); change = its change within the sweep (rad/s^2,
  /// m/s^2) or null; column_timestamp_ns: W entries by staggered column; pixel_shift_by_row: H
  /// entries or null (0). Inactive (identity) for a zero motion or missing timestamps.
  void set(const double velocity[6], const double change[6], const int64_t* column_timestamp_ns,
           const int32_t* pixel_shift_by_row, int height, int width);
  void clear() { active_ = false; }
  bool active() const { return active_; }

  /// The point as it was fired (sensor frame at its firing time) from deskewed p_d at (row, col).
  Eigen::Vector3f fired(const Eigen::Vector3f& p_d, int row, int col) const {
    if (!active_) return p_d;
    const std::size_t m = staggered_column(row, col);
    return R_scan_column_[m].transpose() * (p_d - t_scan_column_[m]);
  }

 private:
  std::size_t staggered_column(int row, int col) const {
    int m = (col - shift_[static_cast<std::size_t>(row)]) % width_;
    if (m < 0) m += width_;
    return static_cast<std::size_t>(m);
  }

  bool active_ = false;
  int width_ = 0;
  std::vector<int> shift_;
  std::vector<Eigen::Matrix3f> R_scan_column_;  ///< per staggered column: Exp(angular * tau)
  std::vector<Eigen::Vector3f> t_scan_column_;  ///< linear * tau
};

}  // namespace lvo::p2plane
