#pragma once
// Unorganized point clouds -> an organized H x W LidarScan by spherical projection, so the image
// pipeline runs on KITTI / PCD / PLY data. Row: the point's ring if it has one, else its elevation
// mapped linearly from fov_up (row 0) to fov_down (row H-1). Column: azimuth with the Ouster
// convention (column 0 behind the sensor, azimuth decreasing with column). The nearest point
// wins a pixel. The SensorInfo describing the model (no stagger, no beam offsets) is such that
// its XYZ table reproduces each pixel centre's direction.
#include <cstdint>
#include <memory>
#include <string>

#include "lvo/lidar_scan.hpp"
#include "lvo/scan_source.hpp"
#include "lvo/sources/point_files.hpp"

namespace lvo::sources {

/// Fills the unset members of `model` with the defaults of `format` ("kitti", "pcd", "ply").
/// Throws ConfigError for impossible values (rows < 2, fov_up <= fov_down, ...).
BeamModel resolve_beam_model(BeamModel model, const std::string& format);

/// The sensor a beam model stands for (lidar_mode "<columns>x<fps>", LEGACY-like profile).
SensorInfo beam_model_sensor(const BeamModel& model, const std::string& source_name);

struct OrganizeStats {
  std::size_t points = 0, placed = 0, outside_fov = 0, occluded = 0, invalid = 0;
};

/// Projects `points` into a scan of `sensor`'s size; column timestamps are scan_time_ns plus the
/// column's share of one rotation (1 / frame_rate_hz).
LidarScan organize_points(const PointSet& points, const BeamModel& model, const std::shared_ptr<const SensorInfo>& sensor,
                          int64_t scan_time_ns, uint64_t scan_index, OrganizeStats* stats = nullptr);

}  // namespace lvo::sources
