#pragma once
// Header-only bridge from abi.h correspondences to the Eigen views of the math library. Used by
// the plugins (which link lvo::sdk); the compiled library itself never sees an ABI type.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "lvo/geometry/rigid_motion.hpp"
#include "lvo/sdk/abi.h"

namespace lvo::geometry {

/// Owns copies of the points of one call; reuse the object so its capacity is reused.
class AbiPointBuffer {
 public:
  PointPairs assign(const lvo_correspondence_3d* correspondences, std::size_t count) {
    p_prev_m_.resize(count);
    p_cur_m_.resize(count);
    weight_.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      const lvo_correspondence_3d& c = correspondences[i];
      p_prev_m_[i] = Eigen::Vector3d(c.p_prev[0], c.p_prev[1], c.p_prev[2]);
      p_cur_m_[i] = Eigen::Vector3d(c.p_cur[0], c.p_cur[1], c.p_cur[2]);
      weight_[i] = c.weight;
    }
    return PointPairs{p_prev_m_, p_cur_m_, weight_};
  }

 private:
  std::vector<Eigen::Vector3d> p_prev_m_;
  std::vector<Eigen::Vector3d> p_cur_m_;
  std::vector<double> weight_;
};

}  // namespace lvo::geometry
