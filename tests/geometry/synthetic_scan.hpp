#pragma once
// A hand-built organized scan of known geometry for the lifting tests (H = 16, W = 64):
//  - background: a vertical cylinder of radius 10 m around the sensor (range 10 / cos(elev));
//  - an object: a vertical plane 4 m in front of the sensor, facing it, filling columns
//    kObjectFirstCol..kObjectLastCol of every row (depth edges of 10 m vs ~4 m at its sides);
//  - no return ("sky") in rows 0-1, columns 40-45, and at the single pixel (row 8, col 50).
// Ray of (row, col): elevation 15 deg - 2 deg * row; azimuth pi - 2 pi (col + 0.5) / W (column 0
// behind the sensor, azimuth decreasing with the column, as in lidar_scan.hpp).
#include <cmath>
#include <numbers>

#include <Eigen/Core>

#include "lvo/lidar_scan.hpp"

namespace lvo::test {

struct SyntheticScanLayout {
  static constexpr int kHeight = 16;
  static constexpr int kWidth = 64;
  static constexpr double kCylinderRadiusM = 10.0;
  static constexpr int kObjectFirstCol = 20;
  static constexpr int kObjectLastCol = 27;
  static constexpr double kObjectDistanceM = 4.0;

  static double elevation_rad(int row) { return (15.0 - 2.0 * row) * std::numbers::pi / 180.0; }
  static double azimuth_rad(int col) { return std::numbers::pi - 2.0 * std::numbers::pi * (col + 0.5) / kWidth; }
  static Eigen::Vector3d ray(int row, int col) {
    const double e = elevation_rad(row), a = azimuth_rad(col);
    return {std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)};
  }
  /// Unit normal of the object plane (horizontal, towards the middle of its columns); the plane
  /// is {p : normal . p = kObjectDistanceM}.
  static Eigen::Vector3d object_normal() {
    const double a = 0.5 * (azimuth_rad(kObjectFirstCol) + azimuth_rad(kObjectLastCol));
    return {std::cos(a), std::sin(a), 0.0};
  }
  static bool in_object(int col) { return col >= kObjectFirstCol && col <= kObjectLastCol; }
  static bool no_return(int row, int col) { return (row <= 1 && col >= 40 && col <= 45) || (row == 8 && col == 50); }
};

inline LidarScan make_synthetic_scan() {
  using L = SyntheticScanLayout;
  LidarScan scan;
  scan.height = L::kHeight;
  scan.width = L::kWidth;
  const std::size_t n = static_cast<std::size_t>(L::kHeight) * L::kWidth;
  scan.range_m.assign(n, 0.0f);
  scan.xyz_m.assign(3 * n, 0.0f);
  scan.valid.assign(n, 0);
  for (int row = 0; row < L::kHeight; ++row) {
    for (int col = 0; col < L::kWidth; ++col) {
      if (L::no_return(row, col)) continue;
      const Eigen::Vector3d d = L::ray(row, col);
      const double range = L::in_object(col) ? L::kObjectDistanceM / d.dot(L::object_normal())
                                             : L::kCylinderRadiusM / std::cos(L::elevation_rad(row));
      const std::size_t i = static_cast<std::size_t>(row) * L::kWidth + col;
      scan.range_m[i] = static_cast<float>(range);
      for (int k = 0; k < 3; ++k) scan.xyz_m[3 * i + k] = static_cast<float>(range * d[k]);
      scan.valid[i] = 1;
    }
  }
  return scan;
}

/// The scan's own (float) xyz of pixel (row, col), in double.
inline Eigen::Vector3d scan_xyz(const LidarScan& scan, int row, int col) {
  const std::size_t i = static_cast<std::size_t>(row) * scan.width + col;
  return {scan.xyz_m[3 * i], scan.xyz_m[3 * i + 1], scan.xyz_m[3 * i + 2]};
}

}  // namespace lvo::test
