#pragma once
// Direction -> pixel mapping of an organized Ouster scan, learnt from the scan's own xyz.
//
// Ouster xyz is p = (r - n) d + o: beams have per-beam elevation and azimuth offsets, start n mm
// off the spin axis and the lidar origin sits above os_sensor. Within one beam (row) the points
// therefore lie on one cone whose (horizontal distance h, height z) profile is the straight line
// z = slope * h + intercept (intercept absorbs the beam origin and the lidar height), and their
// azimuth is the column's nominal azimuth plus a per-row offset. Both are fitted per row from
// the scan (least squares / median), so no sensor metadata is needed and motion-deskewed xyz is
// handled approximately; the window search of the association absorbs what the model misses.
#include <vector>

#include <Eigen/Core>

#include "lvo/p2plane/organized_cloud.hpp"
#include "lvo/p2plane/sweep_undo.hpp"

namespace lvo::p2plane {

/// atan2 within ~1e-5 rad (a column of a 1024-wide scan is 6e-3 rad), several times faster than
/// std::atan2 in the association loop.
double fast_atan2(double y, double x);

class BeamModel {
 public:
  /// Fits the model from every column_step-th column; false when fewer than two rows have enough
  /// returns (nothing then projects). With `sweep` (a deskewed cloud) the points are fitted as
  /// fired, so the model is the measurement grid's.
  bool fit(const OrganizedCloud& cloud, int column_step = 8, const SweepUndo* sweep = nullptr);
  bool fitted() const { return fitted_; }

  /// Pixel whose beam passes closest to sensor-frame point p; false outside the vertical field
  /// of view (more than half a row beyond the first or last beam) or on the spin axis.
  bool project(const Eigen::Vector3d& p, int& row, int& col) const;
  /// The same with continuous coordinates: row_f, col_f in pixel units, integer values at pixel
  /// centres (row_f in [-0.5, H - 0.5], col_f in [-0.5, W - 0.5)); row/col as project().
  bool project(const Eigen::Vector3d& p, int& row, int& col, double& row_f, double& col_f) const;

  /// Fitted cone of a row (for tests): z = slope * h + intercept_m; azimuth offset in columns.
  double slope(int row) const { return slope_[static_cast<std::size_t>(row)]; }
  double intercept_m(int row) const { return intercept_m_[static_cast<std::size_t>(row)]; }
  double column_offset(int row) const { return column_offset_[static_cast<std::size_t>(row)]; }

 private:
  struct RowFit {
    double slope = 0, intercept_m = 0, column_offset = 0;
    bool line = false;  ///< slope and intercept from a well-spread least-squares fit
    int count = 0;
    double mean_h_m = 0, mean_z_m = 0;
  };
  RowFit fit_row(const OrganizedCloud& cloud, int row, int column_step, const SweepUndo* sweep);
  void fill_weak_rows(std::vector<RowFit>& rows);
  void build_row_lookup();
  /// f(r) = z of row r's cone at horizontal distance h minus z: decreasing in r.
  double cone_minus_z(int row, double h, double z) const {
    return slope_[static_cast<std::size_t>(row)] * h + intercept_m_[static_cast<std::size_t>(row)] - z;
  }

  bool fitted_ = false;
  int height_ = 0, width_ = 0;
  std::vector<double> slope_, intercept_m_, column_offset_;
  double median_intercept_m_ = 0.0;
  /// First guess of the row from (z - median intercept) / h: uniform bins over the slopes
  /// (replaces a binary search over the rows; a short walk on the exact cones follows).
  std::vector<int> row_of_bin_;
  double bin_origin_ = 0.0, bins_per_slope_ = 0.0;
  std::vector<double> h_scratch_, z_scratch_, offset_scratch_;
};

}  // namespace lvo::p2plane
