#include "lvo/lift.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace lvo {

namespace {

/// Read access to one scan by (row, column) with the validity rule of lifting.
class ScanGrid {
 public:
  explicit ScanGrid(const LidarScan& scan) : scan_(scan) {
    const std::size_t n = static_cast<std::size_t>(scan.height) * static_cast<std::size_t>(scan.width);
    if (scan.height <= 0 || scan.width <= 0 || scan.range_m.size() != n || scan.valid.size() != n ||
        scan.xyz_m.size() != 3 * n)
      throw std::invalid_argument("lift: scan " + std::to_string(scan.height) + "x" + std::to_string(scan.width) +
                                  " has range_m/valid/xyz_m of sizes " + std::to_string(scan.range_m.size()) + "/" +
                                  std::to_string(scan.valid.size()) + "/" + std::to_string(scan.xyz_m.size()));
  }
  int height() const { return scan_.height; }
  int width() const { return scan_.width; }
  int wrap_column(int col) const { return ((col % width()) + width()) % width(); }
  std::size_t index(int row, int col) const { return static_cast<std::size_t>(row) * width() + col; }
  bool usable(int row, int col) const {
    const std::size_t i = index(row, col);
    return scan_.valid[i] != 0 && scan_.range_m[i] > 0.0f;
  }
  double range_m(int row, int col) const { return scan_.range_m[index(row, col)]; }
  Eigen::Vector3d xyz_m(int row, int col) const {
    const float* p = &scan_.xyz_m[3 * index(row, col)];
    return {p[0], p[1], p[2]};
  }

 private:
  const LidarScan& scan_;
};

bool ranges_continuous(double a_m, double b_m, double max_jump_fraction) {
  return std::abs(a_m - b_m) <= max_jump_fraction * std::min(a_m, b_m);
}

/// Step 2 of lift.hpp: bilinear over the 2x2 pixel centres around (u, v), or nothing. The
/// 2x2 is columns floor(u - 0.5) and +1, rows floor(v - 0.5) and +1 (clamped), which always
/// contains the nearest pixel (floor(u), floor(v)).
std::optional<LiftedPixel> interpolate_bilinear(const ScanGrid& g, double u_wrapped, double v,
                                                const LiftOptions& options) {
  // Pixel centres sit at integer + 0.5: shift so that x, y are in centre units.
  const double x = u_wrapped - 0.5;
  const double y = std::clamp(v - 0.5, 0.0, static_cast<double>(g.height() - 1));
  const double x0 = std::floor(x);
  const double y0 = std::floor(y);
  const double fx = x - x0;
  const double fy = y - y0;
  const int c0 = g.wrap_column(static_cast<int>(x0));  // x0 = -1 wraps to column W-1
  const int c1 = g.wrap_column(c0 + 1);
  const int r0 = static_cast<int>(y0);
  const int r1 = std::min(r0 + 1, g.height() - 1);

  const std::array<int, 4> rows{r0, r0, r1, r1};
  const std::array<int, 4> cols{c0, c1, c0, c1};
  const std::array<double, 4> weights{(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
  double range_min = std::numeric_limits<double>::infinity(), range_max = 0.0;
  for (int k = 0; k < 4; ++k) {
    if (!g.usable(rows[k], cols[k])) return std::nullopt;
    range_min = std::min(range_min, g.range_m(rows[k], cols[k]));
    range_max = std::max(range_max, g.range_m(rows[k], cols[k]));
  }
  if (!ranges_continuous(range_min, range_max, options.max_depth_jump_fraction)) return std::nullopt;

  LiftedPixel out;
  out.outcome = LiftOutcome::lifted;
  out.interpolated = true;
  for (int k = 0; k < 4; ++k) {
    out.xyz_m += weights[k] * g.xyz_m(rows[k], cols[k]);
    out.range_m += weights[k] * g.range_m(rows[k], cols[k]);
  }
  return out;
}

/// Step 1 of lift.hpp: the nearest pixel unless invalid or at a depth edge; the gate of
/// step 2 too.
LiftedPixel take_nearest_pixel(const ScanGrid& g, double u_wrapped, double v, const LiftOptions& options) {
  LiftedPixel out;
  const int row = static_cast<int>(std::floor(v));
  const int col = g.wrap_column(static_cast<int>(std::floor(u_wrapped)));
  if (!g.usable(row, col)) {
    out.outcome = LiftOutcome::invalid;
    return out;
  }
  const double r = g.range_m(row, col);
  const std::array<std::array<int, 2>, 4> neighbours{{{row, g.wrap_column(col - 1)},
                                                      {row, g.wrap_column(col + 1)},
                                                      {row - 1, col},
                                                      {row + 1, col}}};
  for (const auto& [nr, nc] : neighbours) {
    if (nr < 0 || nr >= g.height() || !g.usable(nr, nc)) continue;
    if (!ranges_continuous(r, g.range_m(nr, nc), options.max_depth_jump_fraction)) {
      out.outcome = LiftOutcome::discontinuity;
      return out;
    }
  }
  out.outcome = LiftOutcome::lifted;
  out.xyz_m = g.xyz_m(row, col);
  out.range_m = r;
  return out;
}

LiftedPixel lift_on_grid(const ScanGrid& g, float u, float v, const LiftOptions& options) {
  LiftedPixel out;
  const double u_d = u, v_d = v;
  if (!std::isfinite(u_d) || !std::isfinite(v_d) || v_d < 0.0 || v_d >= g.height()) {
    out.outcome = LiftOutcome::outside_image;
    return out;
  }
  // Wrap u into [0, W); the guard catches fmod(-tiny) + W rounding to exactly W.
  double u_wrapped = std::fmod(u_d, static_cast<double>(g.width()));
  if (u_wrapped < 0.0) u_wrapped += g.width();
  if (u_wrapped >= g.width()) u_wrapped = 0.0;

  // The nearest pixel is always one of the 2x2 (see interpolate_bilinear), and its check runs
  // on both paths: otherwise an edge pixel's own centre would be accepted (through a 2x2 that
  // happens to lie on the object's side) or rejected depending on the side of the object.
  out = take_nearest_pixel(g, u_wrapped, v_d, options);
  if (out.outcome != LiftOutcome::lifted) return out;
  if (options.subpixel) {
    if (const auto interpolated = interpolate_bilinear(g, u_wrapped, v_d, options)) out = *interpolated;
  }
  if (out.outcome == LiftOutcome::lifted && !(out.range_m >= options.min_range_m && out.range_m <= options.max_range_m))
    out.outcome = LiftOutcome::out_of_range;
  return out;
}

void count_rejection(LiftOutcome outcome, LiftStats& stats) {
  switch (outcome) {
    case LiftOutcome::outside_image: ++stats.outside_image; break;
    case LiftOutcome::invalid: ++stats.invalid; break;
    case LiftOutcome::discontinuity: ++stats.discontinuity; break;
    case LiftOutcome::out_of_range: ++stats.out_of_range; break;
    case LiftOutcome::lifted: ++stats.lifted; break;
  }
}

void store_point(const Eigen::Vector3d& p, double out[3]) {
  out[0] = p.x();
  out[1] = p.y();
  out[2] = p.z();
}

}  // namespace

LiftedPixel lift_pixel_detailed(const LidarScan& scan, float u, float v, const LiftOptions& options) {
  return lift_on_grid(ScanGrid(scan), u, v, options);
}

std::optional<Eigen::Vector3d> lift_pixel(const LidarScan& scan, float u, float v, const LiftOptions& options) {
  const LiftedPixel p = lift_pixel_detailed(scan, u, v, options);
  if (p.outcome != LiftOutcome::lifted) return std::nullopt;
  return p.xyz_m;
}

double lift_weight(double range_prev_m, double range_cur_m, const LiftOptions& options) {
  const double ref = options.weight_reference_range_m;
  if (!(ref > 0.0)) return 1.0;
  const double rel_var_prev = 1.0 + (range_prev_m / ref) * (range_prev_m / ref);
  const double rel_var_cur = 1.0 + (range_cur_m / ref) * (range_cur_m / ref);
  return 2.0 / (rel_var_prev + rel_var_cur);
}

void lift_correspondences(const LidarScan& prev, const LidarScan& cur, const lvo_correspondence_2d* matches,
                          std::size_t count, const LiftOptions& options, std::vector<lvo_correspondence_3d>& out,
                          LiftStats* stats, std::vector<uint32_t>* source_index) {
  const ScanGrid grid_prev(prev);
  const ScanGrid grid_cur(cur);
  if (count > 0 && matches == nullptr) throw std::invalid_argument("lift: matches is null with count > 0");
  out.clear();
  out.reserve(count);
  if (source_index) source_index->clear();
  LiftStats local;
  local.input = count;
  for (std::size_t i = 0; i < count; ++i) {
    const lvo_correspondence_2d& m = matches[i];
    const LiftedPixel p_prev = lift_on_grid(grid_prev, m.u_prev, m.v_prev, options);
    if (p_prev.outcome != LiftOutcome::lifted) {
      count_rejection(p_prev.outcome, local);
      continue;
    }
    const LiftedPixel p_cur = lift_on_grid(grid_cur, m.u_cur, m.v_cur, options);
    count_rejection(p_cur.outcome, local);
    if (p_cur.outcome != LiftOutcome::lifted) continue;
    lvo_correspondence_3d c{};
    store_point(p_prev.xyz_m, c.p_prev);
    store_point(p_cur.xyz_m, c.p_cur);
    c.weight = lift_weight(p_prev.range_m, p_cur.range_m, options);
    out.push_back(c);
    if (source_index) source_index->push_back(static_cast<uint32_t>(i));
  }
  if (stats) *stats = local;
}

}  // namespace lvo
