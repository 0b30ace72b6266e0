#pragma once
// Surface normals of an organized cloud from its image neighbourhood: the cross product of the
// column and row differences around a pixel (central where both neighbours continue the surface,
// one-sided at a depth edge), accepted only where the neighbours lie on that plane. Computed
// lazily (the association touches a fraction of the pixels) and cached until reset().
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "lvo/p2plane/organized_cloud.hpp"

namespace lvo::p2plane {

struct NormalOptions {
  int step_px = 1;                       ///< neighbour distance in pixels (larger: smoother, blurs edges)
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

 private:
  enum State : uint8_t { kUnknown = 0, kPlanar = 1, kNotPlanar = 2 };
  bool compute(int row, int col, Eigen::Vector3f& normal) const;

  OrganizedCloud cloud_;
  NormalOptions options_;
  std::vector<uint8_t> state_;
  std::vector<Eigen::Vector3f> normal_;
};

}  // namespace lvo::p2plane
