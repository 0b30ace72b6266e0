#include "lvo/p2plane/beam_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lvo::p2plane {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kMinRowPoints = 8;
/// Below this spread of horizontal distances a row's line fit is ill-conditioned (a row that
/// sees one wall at one distance); its slope then comes from the median intercept.
constexpr double kMinHorizontalSpreadM = 0.3;
constexpr double kMinHorizontalM = 0.3;  ///< points closer to the axis say little about the cone

double median_of(std::vector<double>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

/// Continuous column (before the per-row offset) of azimuth a: a(col) = pi - 2 pi (col + 0.5) / W.
double nominal_column(double azimuth_rad, int width) {
  return (kPi - azimuth_rad) * width / (2.0 * kPi) - 0.5;
}

}  // namespace

double fast_atan2(double y, double x) {
  // Minimax polynomial of atan on [0, 1] (max error 1e-5 rad), then octant reflection.
  const double ax = std::abs(x), ay = std::abs(y);
  const double mx = std::max(ax, ay);
  if (mx == 0.0) return 0.0;
  const double a = std::min(ax, ay) / mx;
  const double s = a * a;
  double r = ((-0.0464964749 * s + 0.15931422) * s - 0.327622764) * s * a + a;
  if (ay > ax) r = 0.5 * kPi - r;
  if (x < 0) r = kPi - r;
  return y < 0 ? -r : r;
}

BeamModel::RowFit BeamModel::fit_row(const OrganizedCloud& cloud, int row, int column_step, const SweepUndo* sweep) {
  h_scratch_.clear();
  z_scratch_.clear();
  offset_scratch_.clear();
  for (int col = 0; col < cloud.width; col += column_step) {
    const std::size_t i = cloud.index(row, col);
    if (!cloud.is_valid(i)) continue;
    const Eigen::Vector3f p = sweep ? sweep->fired(cloud.point(i), row, col) : cloud.point(i);
    const double h = std::sqrt(double{p.x()} * double{p.x()} + double{p.y()} * double{p.y()});
    if (!(h > kMinHorizontalM) || !std::isfinite(p.z())) continue;
    h_scratch_.push_back(h);
    z_scratch_.push_back(p.z());
    double d = nominal_column(fast_atan2(p.y(), p.x()), cloud.width) - col;
    d -= cloud.width * std::round(d / cloud.width);  // wrap into [-W/2, W/2]
    offset_scratch_.push_back(d);
  }
  RowFit fit;
  fit.count = static_cast<int>(h_scratch_.size());
  if (fit.count < kMinRowPoints) return fit;
  fit.column_offset = median_of(offset_scratch_);
  double mh = 0, mz = 0;
  for (int k = 0; k < fit.count; ++k) mh += h_scratch_[k], mz += z_scratch_[k];
  mh /= fit.count;
  mz /= fit.count;
  double shh = 0, shz = 0;
  for (int k = 0; k < fit.count; ++k) {
    shh += (h_scratch_[k] - mh) * (h_scratch_[k] - mh);
    shz += (h_scratch_[k] - mh) * (z_scratch_[k] - mz);
  }
  if (shh / fit.count >= kMinHorizontalSpreadM * kMinHorizontalSpreadM) {
    fit.slope = shz / shh;
    fit.intercept_m = mz - fit.slope * mh;
    fit.line = true;
  }
  fit.mean_h_m = mh;
  fit.mean_z_m = mz;
  return fit;
}

void BeamModel::fill_weak_rows(std::vector<RowFit>& rows) {
  std::vector<double> intercepts;
  for (const RowFit& r : rows)
    if (r.line) intercepts.push_back(r.intercept_m);
  const double intercept = intercepts.empty() ? 0.0 : median_of(intercepts);
  median_intercept_m_ = intercept;
  // Rows with points but no spread of h: the line through their centroid and the median
  // intercept (the intercept varies little between beams: lidar height minus slope x beam offset).
  for (RowFit& r : rows) {
    if (r.line || r.count < kMinRowPoints) continue;
    r.slope = (r.mean_z_m - intercept) / r.mean_h_m;
    r.intercept_m = intercept;
    r.line = true;
  }
}

bool BeamModel::fit(const OrganizedCloud& cloud, int column_step, const SweepUndo* sweep) {
  fitted_ = false;
  height_ = cloud.height;
  width_ = cloud.width;
  if (!cloud.usable()) return false;
  column_step = std::max(1, column_step);
  std::vector<RowFit> rows(static_cast<std::size_t>(height_));
  for (int row = 0; row < height_; ++row) rows[static_cast<std::size_t>(row)] = fit_row(cloud, row, column_step, sweep);
  fill_weak_rows(rows);
  std::vector<int> known;
  for (int row = 0; row < height_; ++row)
    if (rows[static_cast<std::size_t>(row)].line) known.push_back(row);
  if (known.size() < 2) return false;
  // Rows without returns (sky, absorbing surfaces): slope and intercept interpolated linearly
  // in the row index between the nearest fitted rows, extrapolated beyond the first/last.
  slope_.assign(static_cast<std::size_t>(height_), 0.0);
  intercept_m_.assign(static_cast<std::size_t>(height_), 0.0);
  column_offset_.assign(static_cast<std::size_t>(height_), 0.0);
  std::size_t k = 0;
  for (int row = 0; row < height_; ++row) {
    while (k + 2 < known.size() && known[k + 1] <= row) ++k;
    const RowFit& a = rows[static_cast<std::size_t>(known[k])];
    const RowFit& b = rows[static_cast<std::size_t>(known[k + 1])];
    const RowFit& self = rows[static_cast<std::size_t>(row)];
    const auto r = static_cast<std::size_t>(row);
    if (self.line) {
      slope_[r] = self.slope;
      intercept_m_[r] = self.intercept_m;
      column_offset_[r] = self.column_offset;
      continue;
    }
    const double f = static_cast<double>(row - known[k]) / (known[k + 1] - known[k]);
    slope_[r] = a.slope + f * (b.slope - a.slope);
    intercept_m_[r] = a.intercept_m + f * (b.intercept_m - a.intercept_m);
    column_offset_[r] = 0.0;  // unknown; destaggering already aligns the beams to half a column
  }
  build_row_lookup();
  fitted_ = true;
  return true;
}

void BeamModel::build_row_lookup() {
  // Slopes decrease with the row; bin b covers slope bin_origin_ + b / bins_per_slope_ and
  // stores the first row whose slope is below the bin's upper edge.
  const double top = slope_.front(), bottom = slope_.back();
  const double span = std::max(top - bottom, 1e-6);
  const double margin = span / std::max(1, height_ - 1);
  constexpr int kBins = 4096;
  bin_origin_ = bottom - margin;
  bins_per_slope_ = kBins / (span + 2.0 * margin);
  row_of_bin_.assign(kBins, 0);
  int row = height_ - 1;
  for (int b = 0; b < kBins; ++b) {
    const double upper = bin_origin_ + (b + 1) / bins_per_slope_;
    while (row > 0 && slope_[static_cast<std::size_t>(row - 1)] < upper) --row;
    row_of_bin_[static_cast<std::size_t>(b)] = row;
  }
}

bool BeamModel::project(const Eigen::Vector3d& p, int& row, int& col) const {
  double row_f = 0, col_f = 0;
  return project(p, row, col, row_f, col_f);
}

bool BeamModel::project(const Eigen::Vector3d& p, int& row, int& col, double& row_f, double& col_f) const {
  if (!fitted_) return false;
  const double h = std::sqrt(p.x() * p.x() + p.y() * p.y());
  if (!(h > 1e-6)) return false;
  const double z = p.z();
  const double u = (z - median_intercept_m_) / h;
  const double bin = (u - bin_origin_) * bins_per_slope_;
  const int nbins = static_cast<int>(row_of_bin_.size());
  int r = row_of_bin_[static_cast<std::size_t>(std::clamp(static_cast<int>(bin), 0, nbins - 1))];
  // Walk to lo = the first row with f < 0 (f decreasing in the row; row 0 = top beam).
  while (r > 0 && cone_minus_z(r - 1, h, z) < 0) --r;
  while (r < height_ && cone_minus_z(r, h, z) >= 0) ++r;
  const int lo = r;
  if (height_ < 2) return false;
  if (lo == 0) {
    const double f0 = cone_minus_z(0, h, z);
    const double spacing = f0 - cone_minus_z(1, h, z);
    if (-f0 > 0.5 * spacing) return false;  // above the top beam
    row = 0;
    row_f = f0 / spacing;
  } else if (lo == height_) {
    const double fl = cone_minus_z(height_ - 1, h, z);
    const double spacing = cone_minus_z(height_ - 2, h, z) - fl;
    if (fl > 0.5 * spacing) return false;  // below the bottom beam
    row = height_ - 1;
    row_f = row + fl / spacing;
  } else {
    const double above = cone_minus_z(lo - 1, h, z), below = cone_minus_z(lo, h, z);  // >= 0, < 0
    row = (above < -below) ? lo - 1 : lo;
    row_f = (lo - 1) + above / (above - below);
  }
  // Round to the nearest column; adding W keeps the argument of the truncation positive.
  const double c = nominal_column(fast_atan2(p.y(), p.x()), width_) - column_offset_[static_cast<std::size_t>(row)];
  double c_wrapped = c;  // in (-W, 2W) for any offset within half a turn
  if (c_wrapped < 0) c_wrapped += width_;
  else if (c_wrapped >= width_) c_wrapped -= width_;
  int ci = static_cast<int>(c_wrapped + 0.5);
  if (ci >= width_) ci -= width_;
  col = ci;
  col_f = c_wrapped;
  return true;
}

}  // namespace lvo::p2plane
