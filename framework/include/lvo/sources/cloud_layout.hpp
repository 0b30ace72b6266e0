#pragma once
// How an organized Ouster PointCloud2 maps to pixels (FORMATS.md 2.3): point order (row-major
// or the fw <= 1.13 column-major order), staggered or destaggered columns, and, when no metadata
// JSON is available, the destagger shifts and beam angles estimated from the points themselves.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lvo/rosbag/ros_messages.hpp"
#include "lvo/sensor_info.hpp"
#include "lvo/sources/cloud_fields.hpp"

namespace lvo::sources {

enum class StaggerMode { Auto, Staggered, Destaggered };

struct CloudLayout {
  int height = 0, width = 0;
  bool column_major = false;  ///< point index m*H + u (ouster_example v1.x)
  bool staggered = true;      ///< column = measurement id (else column = azimuth)
  std::vector<int> shifts;    ///< H destagger shifts used to map pixels to firing columns

  /// Index of the point for destaggered pixel (u, v) and the staggered column it fired in.
  std::size_t point_index(int u, int v) const {
    const int m = firing_column(u, v);
    const int column = staggered ? m : v;
    return column_major ? static_cast<std::size_t>(m) * height + u : static_cast<std::size_t>(u) * width + column;
  }
  int firing_column(int u, int v) const {
    int m = (v - shifts[u]) % width;
    return m < 0 ? m + width : m;
  }
};

/// Row-major vs column-major: the ring of point 1 is 1 in a column-major cloud (FORMATS.md 2.3).
bool detect_column_major(const rosbag::PointCloud2& cloud, const OusterCloudFields& f);

/// Destaggered iff the valid points of one column share one azimuth: median in-column azimuth
/// spread below 1.5 columns. `why` receives the measured spread for the log.
bool detect_staggered(const rosbag::PointCloud2& cloud, const OusterCloudFields& f, bool column_major, std::string& why);

/// Per-row shifts from the data: for a staggered cloud from azimuths, for a destaggered one from
/// the per-point `t` (firing time) field (exact); zeros when neither is possible. Azimuth-based
/// shifts are only defined up to a global column offset and are centred on 0.
std::vector<int> estimate_shifts(const rosbag::PointCloud2& cloud, const OusterCloudFields& f, const CloudLayout& layout);

/// A SensorInfo for clouds without metadata: H, W, the given shifts, beam altitude/azimuth angles
/// measured from the points, lidar_to_sensor a pure 180 deg turn about Z (os_sensor convention), and
/// a profile naming the channels present.
SensorInfo synthesize_sensor(const rosbag::PointCloud2& cloud, const OusterCloudFields& f, const CloudLayout& layout,
                             double frame_rate_hz, const std::string& source_name);

}  // namespace lvo::sources
