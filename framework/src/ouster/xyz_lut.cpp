#include "lvo/ouster/xyz_lut.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lvo::ouster {

XyzLut make_xyz_lut(const SensorInfo& s) {
  XyzLut lut;
  lut.height = s.pixels_per_column;
  lut.width = s.columns_per_frame;
  const int H = lut.height, W = lut.width;
  const auto n = static_cast<std::size_t>(H) * static_cast<std::size_t>(W);
  lut.direction.assign(n * 3, 0.0);
  lut.offset_m.assign(n * 3, 0.0);
  if (H <= 0 || W <= 0) return lut;

  const auto& b = s.beam_to_lidar_transform;
  const double bx = b[3], bz = b[11];
  const double beam_norm = bz == 0.0 ? bx : std::hypot(bx, bz);  // SDK: n = bx when bz == 0
  const auto& t = s.lidar_to_sensor_transform;
  const bool per_pixel = s.beam_altitude_angles_deg.size() == n;
  const double two_pi = 2.0 * std::numbers::pi;

  for (int i = 0; i < H; ++i) {
    for (int m = 0; m < W; ++m) {
      const std::size_t k = static_cast<std::size_t>(i) * static_cast<std::size_t>(W) + static_cast<std::size_t>(m);
      const std::size_t a = per_pixel ? k : static_cast<std::size_t>(i);
      const double encoder = two_pi * (1.0 - static_cast<double>(m) / W);
      const double azimuth = -two_pi * s.beam_azimuth_angles_deg[a] / 360.0;
      const double altitude = two_pi * s.beam_altitude_angles_deg[a] / 360.0;
      const double d[3] = {std::cos(encoder + azimuth) * std::cos(altitude),
                           std::sin(encoder + azimuth) * std::cos(altitude), std::sin(altitude)};
      const double o[3] = {bx * std::cos(encoder) - beam_norm * d[0], bx * std::sin(encoder) - beam_norm * d[1],
                           bz - beam_norm * d[2]};
      for (int r = 0; r < 3; ++r) {
        // Rotate into os_sensor; the translation (mm) goes into the offset only.
        const double dr = t[4 * r] * d[0] + t[4 * r + 1] * d[1] + t[4 * r + 2] * d[2];
        const double orr = t[4 * r] * o[0] + t[4 * r + 1] * o[1] + t[4 * r + 2] * o[2] + t[4 * r + 3];
        lut.direction[3 * k + r] = dr;
        lut.offset_m[3 * k + r] = orr * 0.001;
      }
    }
  }
  return lut;
}

void cartesian(const XyzLut& lut, std::span<const uint32_t> range_mm, std::span<float> xyz_m) {
  const std::size_t n = std::min(range_mm.size(), xyz_m.size() / 3);
  for (std::size_t k = 0; k < n && 3 * k + 2 < lut.direction.size(); ++k) {
    const uint32_t r = range_mm[k];
    for (int c = 0; c < 3; ++c)
      xyz_m[3 * k + c] =
          r == 0 ? 0.0f : static_cast<float>(r * 0.001 * lut.direction[3 * k + c] + lut.offset_m[3 * k + c]);
  }
}

}  // namespace lvo::ouster
