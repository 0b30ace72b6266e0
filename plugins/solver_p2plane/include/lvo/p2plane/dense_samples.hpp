#pragma once
// The pixels of the current scan the dense term aligns: a subsampled grid of returns within the
// range limits that are not on a depth edge.
#include <vector>

#include <Eigen/Core>

#include "lvo/p2plane/organized_cloud.hpp"

namespace lvo::p2plane {

struct SampleOptions {
  int row_stride = 2;  ///< every row_stride-th row
  int col_stride = 4;  ///< every col_stride-th column (shifted by half a stride on alternate rows)
  /// Nearer returns are skipped: a handheld sensor sees its operator, who moves with it and
  /// would pull the estimate towards "no motion".
  double min_range_m = 1.0;
  double max_range_m = 150.0;
  /// A pixel whose left or right neighbour's range differs more than this fraction is a mixed
  /// pixel on a depth edge (its point lies between two surfaces).
  double max_depth_jump_fraction = 0.1;
};

struct DenseSample {
  Eigen::Vector3d p_m;  ///< xyz in the sensor frame of `cur`
  int row = 0, col = 0;
};

/// Fills `samples` with the selected pixels; empty if the cloud is unusable.
void select_dense_samples(const OrganizedCloud& cur, const SampleOptions& options, std::vector<DenseSample>& samples);

}  // namespace lvo::p2plane
