#pragma once
// Per-pixel XYZ look-up table (FORMATS.md 3.4, SDK make_xyz_lut): p = range * direction + offset,
// in the os_sensor frame (lidar_to_sensor applied), metres. Indexed over the STAGGERED image,
// row-major i * W + m.
#include <cstdint>
#include <span>
#include <vector>

#include "lvo/sensor_info.hpp"

namespace lvo::ouster {

struct XyzLut {
  int height = 0, width = 0;
  std::vector<double> direction;  ///< H*W*3 unit vectors (rotated into os_sensor)
  std::vector<double> offset_m;   ///< H*W*3, metres (beam origin offset + lidar_to_sensor translation)
};

/// Builds the table; beam angle arrays may have H or H*W entries.
XyzLut make_xyz_lut(const SensorInfo& sensor);

/// range_mm (H*W staggered) -> xyz_m (H*W*3 staggered). Pixels with range 0 give (0, 0, 0).
void cartesian(const XyzLut& lut, std::span<const uint32_t> range_mm, std::span<float> xyz_m);

}  // namespace lvo::ouster
