#pragma once
// Surface normals of an organized cloud from its image neighbourhood: the cross product of the
// column and row differences around a pixel (central where both neighbours continue the surface,
// one-sided at a depth edge), accepted only where the neighbours lie on that plane. Computed
// lazily (the association touches a fraction of the pixels) and cached until reset().
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "lvo/p2plane/organized_cloud.hpp"

namespace lvo::p2plane {

struct NormalOptions {
  int step_px = 1;                       ///< neighbour distance in pixels at least (larger: smoother, blurs edges)
  /// Neighbours at least this far apart across the pixel (the step grows at short range): the
  /// range noise of pixels a few millimetres apart turns a wall's normal by tens of degrees,
  /// which both adds noise and fakes information along directions no surface observes.
  double min_baseline_m = 0.0;
  int max_step_px = 8;                   ///< ... up to this many pixels
  double max_depth_jump_fraction = 0.1;  ///< a neighbour whose range differs more is across an edge
  /// A neighbour further than tolerance_m + tolerance_fraction * |neighbour - pixel| from the
  /// plane makes the pixel non-planar (corner, fold, clutter).
  double plane_tolerance_m = 0.02;
  double plane_tolerance_fraction = 0.15;
};

class PlaneNormals {
 public:
  /// Forgets the cache; `cloud` must outlive the following at() calls.
  void reset(const OrganizedCloud& cloud, const NormalOptions& options);
  /// Unit normal (facing the sensor) at pixel (row, col), or nullptr when the neighbourhood is
  /// not a plane.
  const Eigen::Vector3f* at(int row, int col);
  /// Software prefetch of the cache entry of pixel (row, col) (no effect on the result).
  void prefetch_state(int row, int col) const {
    const std::size_t i = cloud_.index(row, col);
    __builtin_prefetch(state_.data() + i);
    __builtin_prefetch(normal_.data() + i);
  }
  /// Software prefetch of what at(row, col) will read: the cache entry and, when the normal is
  /// not computed yet, the neighbours it is computed from (no effect on the result).
  void prefetch(int row, int col) const;

 private:
  enum State : uint8_t { kUnknown = 0, kPlanar = 1, kNotPlanar = 2 };
  bool compute(int row, int col, Eigen::Vector3f& normal) const;

  /// Pixel step that puts the two neighbours min_baseline_m apart at `range_m` for pixels
  /// `angle_rad` apart.
  int step_for(float range_m, float angle_rad) const;

  /// step_for(range, angle) of one angle as a table of range thresholds (built by reset()).
  class StepTable {
   public:
    void build(const PlaneNormals& normals, float angle_rad);
    int step(const PlaneNormals& normals, float range_m, float angle_rad) const {
      if (!exact_ || !(range_m >= min_range_m_)) return normals.step_for(range_m, angle_rad);
      int s = first_, k = 0;
      while (k < count_ && !(range_m >= threshold_m_[static_cast<std::size_t>(k)])) ++s, ++k;
      return s;
    }

   private:
    static constexpr int kMaxThresholds = 64;
    int first_ = 1, count_ = 0;
    bool exact_ = false;
    float min_range_m_ = 0.0f;
    /// threshold_m_[k]: the smallest range whose step is at most first_ + k.
    std::array<float, kMaxThresholds> threshold_m_{};
  };

  OrganizedCloud cloud_;
  NormalOptions options_;
  StepTable column_steps_, row_steps_;
  float column_angle_rad_ = 0.0f, row_angle_rad_ = 0.0f;  ///< angular pitch of the grid
  std::vector<uint8_t> state_;
  std::vector<Eigen::Vector3f> normal_;
};

}  // namespace lvo::p2plane
