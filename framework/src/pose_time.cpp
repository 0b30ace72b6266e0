#include "lvo/pose_time.hpp"

#include <algorithm>
#include <cmath>

namespace lvo {

int64_t pose_time_ns(int64_t first_column_ns, int64_t last_column_ns, double fraction) {
  if (last_column_ns <= first_column_ns) return first_column_ns;
  const double sweep_ns = static_cast<double>(last_column_ns - first_column_ns);
  return first_column_ns + static_cast<int64_t>(std::llround(fraction * sweep_ns));
}

int64_t pose_time_ns(const LidarScan& scan, double fraction) {
  if (scan.width <= 0 || static_cast<int>(scan.column_timestamp_ns.size()) != scan.width) return scan.timestamp_ns();
  const int64_t last_ns = *std::max_element(scan.column_timestamp_ns.begin(), scan.column_timestamp_ns.end());
  return pose_time_ns(scan.timestamp_ns(), last_ns, fraction);
}

}  // namespace lvo
