#pragma once
// LidarScan -> the forms lvo convert writes: an ouster-ros PointCloud2 ("original" point type,
// destaggered, os_sensor frame, FORMATS.md 2.2/2.3a), a staggered RawFrame for the packet
// encoder, and a metadata JSON (legacy flat dialect) for sensors that came without one.
#include <string>

#include "lvo/lidar_scan.hpp"
#include "lvo/ouster/raw_frame.hpp"
#include "lvo/rosbag/ros_messages.hpp"

namespace lvo::sources {

/// ouster-ros >= 0.10 layout: x,y,z F32 @0/4/8, intensity F32 @16, t U32 @20 (ns since the scan
/// stamp = column 0 time), reflectivity U16 @24, ring U16 @26, ambient U16 @28, range U32 @32 (mm),
/// point_step 48, H x W destaggered row-major, (0,0,0) for no return. seq = scan.scan_index.
rosbag::PointCloud2 make_ouster_cloud(const LidarScan& scan, const std::string& frame_id = "os_sensor");

/// The staggered packet fields of a scan (inverse of ouster::make_lidar_scan up to XYZ, which the
/// decoder recomputes from range): range mm, channels, per-column timestamps/status.
ouster::RawFrame scan_to_raw_frame(const LidarScan& scan, const SensorInfo& sensor);

/// A legacy flat metadata JSON that ouster::parse_metadata_text reads back into `sensor`.
std::string sensor_metadata_json(const SensorInfo& sensor);

}  // namespace lvo::sources
