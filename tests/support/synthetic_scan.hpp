#pragma once
// A LidarScan made by ray casting an ideal spinning sensor inside a textured box room: exact
// geometry and channels with rich texture, for tests that must not depend on real recordings.
#include <Eigen/Core>

#include "lvo/lidar_scan.hpp"

namespace lvo::test {

struct SyntheticScanOptions {
  int height = 64;
  int width = 1024;
  double vertical_fov_deg = 45.0;  ///< symmetric about the horizon
  /// Pose of the sensor in the room (the room is [-12,12] x [-8,8] x [-2,4] m around the origin).
  Eigen::Matrix4d T_room_sensor = Eigen::Matrix4d::Identity();
  bool with_signal = true;
  bool with_near_ir = true;
  bool with_reflectivity = true;
  uint64_t scan_index = 0;
  int64_t start_time_ns = 1'000'000'000;
};

/// Column v of the destaggered image looks at azimuth 2*pi*(1 - (v + 0.5)/W) in the sensor
/// frame's xy plane (Ouster convention, column 0 behind the sensor); row u at elevation from
/// +fov/2 (u = 0) to -fov/2. Texture is a function of the hit point, so it moves with the room.
LidarScan make_room_scan(const SyntheticScanOptions& options = {});

/// The same scan with every channel and xyz shifted right by k columns (circularly) and xyz
/// rotated by the matching yaw: exactly what a pure yaw of the sensor by -2*pi*k/W produces.
LidarScan shift_columns(const LidarScan& scan, int k);

}  // namespace lvo::test
