#pragma once
// The host's motion deskew of the previous scan, undone for the association. Deskewed xyz are
// the geometry in the scan-time frame (what the residuals need), but the organized grid is the
// MEASUREMENT grid: a point lies on its pixel's ray only as fired. Undoing the host's motion
// (sweep_timing.hpp; abi.h deskew_velocity_prev, deskew_change_prev) for the pixel's column
// maps a query back onto the grid.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "lvo/p2plane/sweep_timing.hpp"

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
    const std::size_t m = timing_.column(row, col);
    return R_scan_column_[m].transpose() * (p_d - t_scan_column_[m]);
  }

 private:
  bool active_ = false;
  SweepTiming timing_;
  std::vector<Eigen::Matrix3f> R_scan_column_;  ///< per staggered column: the host's rotation
  std::vector<Eigen::Vector3f> t_scan_column_;  ///< ... and translation
};

}  // namespace lvo::p2plane
