#include "lvo/p2plane/plane_normals.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <Eigen/Geometry>

namespace lvo::p2plane {

void PlaneNormals::reset(const OrganizedCloud& cloud, const NormalOptions& options) {
  cloud_ = cloud;
  options_ = options;
  options_.step_px = std::max(1, options_.step_px);
  options_.max_step_px = std::max(options_.step_px, options_.max_step_px);
  state_.assign(cloud.size(), kUnknown);
  normal_.resize(cloud.size());
  // Angular pitch of columns (a full turn) and of rows (measured: beam spacings differ between
  // sensors), from the directions of vertically adjacent valid pixels in a few columns.
  column_angle_rad_ = cloud.width > 0 ? static_cast<float>(2.0 * M_PI / cloud.width) : 0.0f;
  row_angle_rad_ = column_angle_rad_;
  if (options_.min_baseline_m > 0.0 && cloud.height > 1) {
    double sum = 0.0;
    int n = 0;
    for (int c = 0; c < cloud.width; c += std::max(1, cloud.width / 64)) {
      Eigen::Vector3f below = Eigen::Vector3f::Zero();  // the direction of row r + 1 of the last pair
      bool below_known = false;
      for (int r = 0; r + 1 < cloud.height; ++r) {
        const std::size_t i = cloud.index(r, c), j = cloud.index(r + 1, c);
        const bool known = below_known;
        below_known = false;
        if (!cloud.is_valid(i) || !cloud.is_valid(j)) continue;
        const Eigen::Vector3f a = known ? below : cloud.point(i).normalized(), b = cloud.point(j).normalized();
        below = b;
        below_known = true;
        sum += std::atan2(a.cross(b).norm(), a.dot(b));
        ++n;
      }
    }
    if (n > 0) row_angle_rad_ = static_cast<float>(sum / n);
  }
  column_steps_.build(*this, column_angle_rad_);
  row_steps_.build(*this, row_angle_rad_);
}

int PlaneNormals::step_for(float range_m, float angle_rad) const {
  if (!(options_.min_baseline_m > 0.0) || !(angle_rad > 0.0f) || !(range_m > 0.0f)) return options_.step_px;
  // Central differences span two steps.
  const double step = std::ceil(options_.min_baseline_m / (2.0 * range_m * angle_rad));
  return std::clamp(static_cast<int>(step), options_.step_px, options_.max_step_px);
}

void PlaneNormals::StepTable::build(const PlaneNormals& normals, float angle_rad) {
  // step_for is non-increasing in the range (every operation in it is monotonic), so the range
  // from which on the step is at most n is found by bisection over the positive floats (ordered
  // like their bit patterns); lookups then return exactly what step_for returns. Ranges below
  // min_range_m_ (where the quotient would approach the int limit) and odd options keep step_for.
  exact_ = false;
  count_ = 0;
  first_ = normals.options_.step_px;
  const double baseline_m = normals.options_.min_baseline_m;
  if (!(baseline_m > 0.0) || !(angle_rad > 0.0f) || !std::isfinite(baseline_m) || !std::isfinite(angle_rad)) return;
  min_range_m_ = static_cast<float>(2.0 * baseline_m / (2.0 * 1e6 * angle_rad));  // quotient <= 1e6 / 2 above
  if (!(min_range_m_ > 0.0f) || !std::isfinite(min_range_m_)) return;
  std::uint32_t min_bits = 0;
  std::memcpy(&min_bits, &min_range_m_, sizeof min_bits);
  for (int n = first_; n < normals.options_.max_step_px; ++n) {
    if (count_ == kMaxThresholds) return;
    auto at_most_n = [&](std::uint32_t bits) {
      float r = 0.0f;
      std::memcpy(&r, &bits, sizeof r);
      return normals.step_for(r, angle_rad) <= n;
    };
    std::uint32_t lo = min_bits, hi = 0x7f800000u;  // +inf: step_px
    if (at_most_n(lo)) {
      hi = lo;
    } else {
      while (hi - lo > 1) {  // invariant: !at_most_n(lo), at_most_n(hi)
        const std::uint32_t mid = lo + (hi - lo) / 2;
        (at_most_n(mid) ? hi : lo) = mid;
      }
    }
    std::memcpy(&threshold_m_[static_cast<std::size_t>(count_)], &hi, sizeof(float));
    ++count_;
  }
  exact_ = true;
}

const Eigen::Vector3f* PlaneNormals::at(int row, int col) {
  const std::size_t i = cloud_.index(row, col);
  if (state_[i] == kUnknown) state_[i] = compute(row, col, normal_[i]) ? kPlanar : kNotPlanar;
  return state_[i] == kPlanar ? &normal_[i] : nullptr;
}

void PlaneNormals::prefetch(int row, int col) const {
  const std::size_t i = cloud_.index(row, col);
  __builtin_prefetch(normal_.data() + i);
  if (state_[i] != kUnknown || !cloud_.is_valid(i)) return;
  const float range = cloud_.range(i);
  const int s_col = column_steps_.step(*this, range, column_angle_rad_), s_row = row_steps_.step(*this, range, row_angle_rad_);
  auto touch = [&](int r, int c) {
    if (r < 0 || r >= cloud_.height) return;
    const std::size_t j = cloud_.index(r, cloud_.wrap_col(c));
    __builtin_prefetch(cloud_.valid + j);
    if (cloud_.range_m) __builtin_prefetch(cloud_.range_m + j);
    __builtin_prefetch(cloud_.xyz_m + 3 * j);
    __builtin_prefetch(cloud_.xyz_m + 3 * j + 2);
  };
  touch(row, col - s_col);
  touch(row, col + s_col);
  touch(row - s_row, col);
  touch(row + s_row, col);
}

bool PlaneNormals::compute(int row, int col, Eigen::Vector3f& normal) const {
  const std::size_t i = cloud_.index(row, col);
  if (!cloud_.is_valid(i)) return false;
  const Eigen::Vector3f p = cloud_.point(i);
  const float range = cloud_.range(i);
  const int s_col = column_steps_.step(*this, range, column_angle_rad_), s_row = row_steps_.step(*this, range, row_angle_rad_);
  // A neighbour continues the surface if it is valid and its range is within the jump fraction.
  auto neighbour = [&](int r, int c, Eigen::Vector3f& q) {
    if (r < 0 || r >= cloud_.height) return false;
    const std::size_t j = cloud_.index(r, cloud_.wrap_col(c));
    if (!cloud_.is_valid(j)) return false;
    if (std::abs(cloud_.range(j) - range) > options_.max_depth_jump_fraction * range) return false;
    q = cloud_.point(j);
    return true;
  };
  Eigen::Vector3f left = Eigen::Vector3f::Zero(), right = left, up = left, down = left;
  const bool has_left = neighbour(row, col - s_col, left), has_right = neighbour(row, col + s_col, right);
  const bool has_up = neighbour(row - s_row, col, up), has_down = neighbour(row + s_row, col, down);
  if (!(has_left || has_right) || !(has_up || has_down)) return false;
  // Differences that never contain p itself: then the normal's error is independent of p's own
  // range noise, which is in the residual n . (T p_cur - p) it is used in (a one-sided p - up
  // correlates them). Rows: central, else the two next ones on the side that exists (the top and
  // bottom rows); columns wrap, so both sides exist unless one is invalid. Measured (default.yaml,
  // simulated urban walk / loop / corridor loop): drift 0.56 -> 0.46 %, 0.92 -> 0.58 %, 0.58 ->
  // 0.46 %, the per-step roll bias +0.0058 -> +0.0035 and +0.0048 -> +0.0020 deg; per-step
  // translation 2-6 % worse (docs/ACCURACY.md problem 8).
  // The surface direction along one image axis (dr, dc per step) without p: before -> after,
  // else from the side that exists, its neighbour one step further out.
  auto along = [&](bool has_before, const Eigen::Vector3f& before, bool has_after, const Eigen::Vector3f& after,
                   int dr, int dc, Eigen::Vector3f& direction) {
    if (has_before && has_after) {
      direction = after - before;
      return true;
    }
    Eigen::Vector3f further;
    if (has_after) {
      if (!neighbour(row + 2 * dr, col + 2 * dc, further)) return false;
      direction = further - after;
    } else {
      if (!neighbour(row - 2 * dr, col - 2 * dc, further)) return false;
      direction = before - further;
    }
    return true;
  };
  Eigen::Vector3f along_col, along_row;
  if (!along(has_up, up, has_down, down, s_row, 0, along_col)) return false;
  if (!along(has_left, left, has_right, right, 0, s_col, along_row)) return false;
  Eigen::Vector3f n = along_row.cross(along_col);
  const float norm = n.norm();
  if (!(norm > 1e-12f)) return false;
  n /= norm;
  // Planarity: every neighbour used must lie on the plane through p.
  const bool quick_accept = options_.plane_tolerance_fraction >= 0.0;
  auto on_plane = [&](bool has, const Eigen::Vector3f& q) {
    if (!has) return true;
    const Eigen::Vector3f d = q - p;
    const float off = std::abs(n.dot(d));
    // Within the fixed tolerance passes whatever the distance adds (no square root needed).
    if (quick_accept && off <= options_.plane_tolerance_m) return true;
    return off <= options_.plane_tolerance_m + options_.plane_tolerance_fraction * d.norm();
  };
  if (!on_plane(has_left, left) || !on_plane(has_right, right) || !on_plane(has_up, up) || !on_plane(has_down, down))
    return false;
  if (n.dot(p) > 0) n = -n;
  normal = n;
  return true;
}

}  // namespace lvo::p2plane
