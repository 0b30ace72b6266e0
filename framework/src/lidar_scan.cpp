#include "lvo/lidar_scan.hpp"

namespace lvo {

int64_t LidarScan::pixel_timestamp_ns(int u, int v) const {
  // Destaggered column v of row u was fired at staggered column (v - shift[u]) mod W.
  const int shift = (sensor && u < static_cast<int>(sensor->pixel_shift_by_row.size()))
                        ? sensor->pixel_shift_by_row[u]
                        : 0;
  int m = (v - shift) % width;
  if (m < 0) m += width;
  return column_timestamp_ns[static_cast<size_t>(m)];
}

}  // namespace lvo
