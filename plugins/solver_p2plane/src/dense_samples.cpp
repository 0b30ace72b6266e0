#include "lvo/p2plane/dense_samples.hpp"

#include <algorithm>
#include <cmath>

namespace lvo::p2plane {

void select_dense_samples(const OrganizedCloud& cur, const SampleOptions& options, std::vector<DenseSample>& samples) {
  samples.clear();
  if (!cur.usable()) return;
  const int row_stride = std::max(1, options.row_stride), col_stride = std::max(1, options.col_stride);
  samples.reserve(cur.size() / static_cast<std::size_t>(row_stride * col_stride) + 1);
  auto continuous = [&](std::size_t j, float range) {
    return cur.is_valid(j) && std::abs(cur.range(j) - range) <= options.max_depth_jump_fraction * range;
  };
  for (int row = 0; row < cur.height; row += row_stride) {
    // Alternate rows start half a stride later: a quincunx covers the image more evenly.
    const int first_col = ((row / row_stride) % 2) * (col_stride / 2);
    for (int col = first_col; col < cur.width; col += col_stride) {
      const std::size_t i = cur.index(row, col);
      if (!cur.is_valid(i)) continue;
      const float range = cur.range(i);
      if (!(range >= options.min_range_m && range <= options.max_range_m)) continue;
      if (!continuous(cur.index(row, cur.wrap_col(col - 1)), range) || !continuous(cur.index(row, cur.wrap_col(col + 1)), range))
        continue;
      const Eigen::Vector3f p = cur.point(i);
      if (!p.allFinite()) continue;
      samples.push_back({p.cast<double>(), row, col});
    }
  }
}

}  // namespace lvo::p2plane
