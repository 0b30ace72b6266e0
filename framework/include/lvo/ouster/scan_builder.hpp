#pragma once
// RawFrame (staggered packet fields) -> lvo::LidarScan (destaggered, metres, XYZ in os_sensor).
#include <cstdint>
#include <memory>

#include "lvo/lidar_scan.hpp"
#include "lvo/ouster/raw_frame.hpp"
#include "lvo/ouster/xyz_lut.hpp"

namespace lvo::ouster {

/// Column timestamps (ns) for all W columns: received valid columns keep theirs, the others are
/// extrapolated from the nearest earlier (else the first later) valid column with the nominal
/// spacing 1 / (fps * W). All zeros if no column is valid.
std::vector<int64_t> fill_column_timestamps(const RawFrame& raw, double frame_rate_hz);

/// Builds the scan the rest of lidarvo consumes (contract in lidar_scan.hpp).
LidarScan make_lidar_scan(const RawFrame& raw, const std::shared_ptr<const SensorInfo>& sensor, const XyzLut& lut,
                          uint64_t scan_index);

}  // namespace lvo::ouster
