#include "lvo/p2plane/plane_normals.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace lvo::p2plane {

void PlaneNormals::reset(const OrganizedCloud& cloud, const NormalOptions& options) {
  cloud_ = cloud;
  options_ = options;
  options_.step_px = std::max(1, options_.step_px);
  state_.assign(cloud.size(), kUnknown);
  normal_.resize(cloud.size());
}

const Eigen::Vector3f* PlaneNormals::at(int row, int col) {
  const std::size_t i = cloud_.index(row, col);
  if (state_[i] == kUnknown) state_[i] = compute(row, col, normal_[i]) ? kPlanar : kNotPlanar;
  return state_[i] == kPlanar ? &normal_[i] : nullptr;
}

bool PlaneNormals::compute(int row, int col, Eigen::Vector3f& normal) const {
  const std::size_t i = cloud_.index(row, col);
  if (!cloud_.is_valid(i)) return false;
  const Eigen::Vector3f p = cloud_.point(i);
  const float range = cloud_.range(i);
  const int s = options_.step_px;
  // A neighbour continues the surface if it is valid and its range is within the jump fraction.
  auto neighbour = [&](int r, int c, Eigen::Vector3f& q) {
    if (r < 0 || r >= cloud_.height) return false;
    const std::size_t j = cloud_.index(r, cloud_.wrap_col(c));
    if (!cloud_.is_valid(j)) return false;
    if (std::abs(cloud_.range(j) - range) > options_.max_depth_jump_fraction * range) return false;
    q = cloud_.point(j);
    return true;
  };
  Eigen::Vector3f left, right, up, down;
  const bool has_left = neighbour(row, col - s, left), has_right = neighbour(row, col + s, right);
  const bool has_up = neighbour(row - s, col, up), has_down = neighbour(row + s, col, down);
  if (!(has_left || has_right) || !(has_up || has_down)) return false;
  // Central differences where possible: they do not contain p's own range noise, so the normal
  // and the residual n . (T p_cur - p) it is used in have independent errors.
  const Eigen::Vector3f along_row = has_left && has_right ? right - left : (has_right ? right - p : p - left);
  const Eigen::Vector3f along_col = has_up && has_down ? down - up : (has_down ? down - p : p - up);
  Eigen::Vector3f n = along_row.cross(along_col);
  const float norm = n.norm();
  if (!(norm > 1e-12f)) return false;
  n /= norm;
  // Planarity: every neighbour used must lie on the plane through p.
  auto on_plane = [&](bool has, const Eigen::Vector3f& q) {
    if (!has) return true;
    const Eigen::Vector3f d = q - p;
    return std::abs(n.dot(d)) <= options_.plane_tolerance_m + options_.plane_tolerance_fraction * d.norm();
  };
  if (!on_plane(has_left, left) || !on_plane(has_right, right) || !on_plane(has_up, up) || !on_plane(has_down, down))
    return false;
  if (n.dot(p) > 0) n = -n;
  normal = n;
  return true;
}

}  // namespace lvo::p2plane
