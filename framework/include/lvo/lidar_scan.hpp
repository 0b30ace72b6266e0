#pragma once
// The organized scan every stage after the reader works on (ARCHITECTURE.md "data path").
#include <cstdint>
#include <memory>
#include <vector>

#include "lvo/sensor_info.hpp"

namespace lvo {

/// One full rotation, H x W, DESTAGGERED (column = azimuth, column 0 behind the sensor,
/// azimuth decreasing with column; row 0 = top beam). The pixel in row u, column v is at index
/// u * W + v (row first here; note lvo_correspondence_2d's u is the COLUMN, v the ROW).
/// Channels a profile lacks are empty vectors, never zeros (see has_signal() etc.).
struct LidarScan {
  int height = 0;  ///< H, beams
  int width = 0;   ///< W, columns

  std::vector<float> range_m;          ///< H*W, metres; 0 where there is no return
  std::vector<uint16_t> signal;        ///< H*W, signal photons ("intensity"); empty if absent
  std::vector<uint16_t> near_ir;       ///< H*W, near-IR/ambient photons (RNG15: x16 scaled); empty if absent
  std::vector<uint16_t> reflectivity;  ///< H*W, calibrated reflectivity; empty if absent
  std::vector<float> xyz_m;            ///< H*W*3, os_sensor frame (after lidar_to_sensor), metres
  std::vector<uint8_t> valid;          ///< H*W, 1 = return with range > 0 in a valid column

  /// W entries indexed by STAGGERED column (measurement id): firing time of that column, ns
  /// of the sensor clock. Missing columns are extrapolated from their neighbours.
  std::vector<int64_t> column_timestamp_ns;
  std::vector<uint8_t> column_valid;   ///< W entries by measurement id: 1 = column received & status ok

  uint32_t frame_id = 0;               ///< from the packets (wraps)
  uint64_t scan_index = 0;             ///< 0-based position in the recording
  std::shared_ptr<const SensorInfo> sensor;  ///< the metadata the scan was decoded with

  bool has_signal() const { return !signal.empty(); }
  bool has_near_ir() const { return !near_ir.empty(); }
  bool has_reflectivity() const { return !reflectivity.empty(); }

  /// Scan time: the timestamp of column 0 (measurement id 0), ns. What the stages' steps are
  /// between; trajectory.tum is at the pose time a little later (lvo/pose_time.hpp).
  int64_t timestamp_ns() const { return column_timestamp_ns.empty() ? 0 : column_timestamp_ns.front(); }

  /// Firing time of destaggered pixel (u, v): its source column is (v - shift[u]) mod W.
  int64_t pixel_timestamp_ns(int u, int v) const;
};

}  // namespace lvo
