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

BeamModel::RowFit BeamModel::fit_row(const OrganizedCloud& cloud, int row, int column_step) {
  h_scratch_.clear();
  z_scratch_.clear();
  offset_scratch_.clear();
  for (int col = 0; col < cloud.width; col += column_step) {
    const std::size_t i = cloud.index(row, col);
    if (!cloud.is_valid(i)) continue;
    const Eigen::Vector3f p = cloud.point(i);
    const double h = std::hypot(double{p.x()}, double{p.y()});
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

void BeamModel::fill_weak_rows(std::vector<RowFit>& rows) const {
  std::vector<double> intercepts;
  for (const RowFit& r : rows)
    if (r.line) intercepts.push_back(r.intercept_m);
  const double intercept = intercepts.empty() ? 0.0 : median_of(intercepts);
  // Rows with points but no spread of h: the line through their centroid and the median
  // intercept (the intercept varies little between beams: lidar height minus slope x beam offset).
  for (RowFit& r : rows) {
    if (r.line || r.count < kMinRowPoints) continue;
    r.slope = (r.mean_z_m - intercept) / r.mean_h_m;
    r.intercept_m = intercept;
    r.line = true;
  }
}

bool BeamModel::fit(const OrganizedCloud& cloud, int column_step) {
  fitted_ = false;
  height_ = cloud.height;
  width_ = cloud.width;
  if (!cloud.usable()) return false;
  column_step = std::max(1, column_step);
  std::vector<RowFit> rows(static_cast<std::size_t>(height_));
  for (int row = 0; row < height_; ++row) rows[static_cast<std::size_t>(row)] = fit_row(cloud, row, column_step);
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
  fitted_ = true;
  return true;
}

bool BeamModel::project(const Eigen::Vector3d& p, int& row, int& col) const {
  if (!fitted_) return false;
  const double h = std::sqrt(p.x() * p.x() + p.y() * p.y());
  if (!(h > 1e-6)) return false;
  // f(r) = z_r(h) - z is decreasing in r (row 0 = top beam): first row with f < 0.
  auto f = [&](int r) { return slope_[static_cast<std::size_t>(r)] * h + intercept_m_[static_cast<std::size_t>(r)] - p.z(); };
  int lo = 0, hi = height_;  // invariant: f >= 0 before lo, f < 0 from hi on
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    if (f(mid) >= 0) lo = mid + 1;
    else hi = mid;
  }
  if (lo == 0) {
    if (height_ < 2 || -f(0) > 0.5 * (f(0) - f(1))) return false;  // above the top beam
    row = 0;
  } else if (lo == height_) {
    if (height_ < 2 || f(height_ - 1) > 0.5 * (f(height_ - 2) - f(height_ - 1))) return false;
    row = height_ - 1;
  } else {
    row = (f(lo - 1) < -f(lo)) ? lo - 1 : lo;
  }
  double c = nominal_column(fast_atan2(p.y(), p.x()), width_) - column_offset_[static_cast<std::size_t>(row)];
  int ci = static_cast<int>(std::lround(c));
  ci %= width_;
  if (ci < 0) ci += width_;
  col = ci;
  return true;
}

}  // namespace lvo::p2plane
