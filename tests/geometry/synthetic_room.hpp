#pragma once
// Ray-cast organized scans of a convex box-shaped room (every surface point is visible from
// every pose inside, so there is no occlusion to model), for end-to-end geometry tests.
// Ray of (row, col): elevation top_elevation - row * spacing; azimuth pi - 2 pi (col + 0.5) / W.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include <Eigen/Core>

#include "lvo/geometry/rigid_motion.hpp"
#include "lvo/lidar_scan.hpp"

namespace lvo::test {

struct RoomScanner {
  int height = 64;
  int width = 1024;
  double top_elevation_rad = 16.0 * std::numbers::pi / 180.0;
  double elevation_spacing_rad = 0.5 * std::numbers::pi / 180.0;
  /// Planes n . p = c (world frame), normals pointing out of the room.
  std::array<Eigen::Vector4d, 6> walls{Eigen::Vector4d(1, 0, 0, 12.0), Eigen::Vector4d(-1, 0, 0, 9.0),
                                       Eigen::Vector4d(0, 1, 0, 8.0),  Eigen::Vector4d(0, -1, 0, 7.0),
                                       Eigen::Vector4d(0, 0, 1, 4.0),  Eigen::Vector4d(0, 0, -1, 2.0)};

  Eigen::Vector3d ray(int row, int col) const {
    const double e = top_elevation_rad - row * elevation_spacing_rad;
    const double a = std::numbers::pi - 2.0 * std::numbers::pi * (col + 0.5) / width;
    return {std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)};
  }

  /// Continuous (u = column, v = row) pixel position of a sensor-frame point, if in the FOV.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p) const {
    const double a = std::atan2(p.y(), p.x());
    const double e = std::asin(p.z() / p.norm());
    double u = (std::numbers::pi - a) * width / (2.0 * std::numbers::pi);
    u = std::fmod(u, static_cast<double>(width));
    if (u < 0) u += width;
    const double v = (top_elevation_rad - e) / elevation_spacing_rad + 0.5;
    if (!(v >= 0.0 && v < height)) return std::nullopt;
    return Eigen::Vector2d(u, v);
  }

  /// Scan taken by a sensor at world pose T_world_sensor.
  LidarScan scan(const geometry::RigidMotion& T_world_sensor) const {
    LidarScan s;
    s.height = height;
    s.width = width;
    const std::size_t n = static_cast<std::size_t>(height) * width;
    s.range_m.assign(n, 0.0f);
    s.xyz_m.assign(3 * n, 0.0f);
    s.valid.assign(n, 0);
    const Eigen::Vector3d origin = T_world_sensor.t_prev_cur;
    for (int row = 0; row < height; ++row) {
      for (int col = 0; col < width; ++col) {
        const Eigen::Vector3d d_sensor = ray(row, col);
        const Eigen::Vector3d d_world = T_world_sensor.R_prev_cur * d_sensor;
        double range = std::numeric_limits<double>::infinity();
        for (const Eigen::Vector4d& w : walls) {
          const double along = w.head<3>().dot(d_world);
          if (along > 1e-12) range = std::min(range, (w[3] - w.head<3>().dot(origin)) / along);
        }
        const std::size_t i = static_cast<std::size_t>(row) * width + col;
        s.range_m[i] = static_cast<float>(range);
        for (int k = 0; k < 3; ++k) s.xyz_m[3 * i + k] = static_cast<float>(range * d_sensor[k]);
        s.valid[i] = 1;
      }
    }
    return s;
  }
};

/// The scan's own (float) xyz of pixel (row, col), in double.
inline Eigen::Vector3d scan_xyz_of(const LidarScan& scan, int row, int col) {
  const std::size_t i = static_cast<std::size_t>(row) * scan.width + col;
  return {scan.xyz_m[3 * i], scan.xyz_m[3 * i + 1], scan.xyz_m[3 * i + 2]};
}

}  // namespace lvo::test
