#pragma once
// sensor_msgs/PointCloud2 from an Ouster driver (any layout of FORMATS.md 2) -> lvo::LidarScan.
// Fields are resolved by name with their declared offsets/types; the point order and staggering
// are detected on the first cloud (or forced) and kept for the stream; `range` is used when it
// agrees with |xyz| (the 2020-12 driver filled it with reflectivity), else |xyz| is used.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "lvo/lidar_scan.hpp"
#include "lvo/rosbag/ros_messages.hpp"
#include "lvo/sources/cloud_layout.hpp"

namespace lvo::sources {

class CloudScanDecoder {
 public:
  /// sensor: metadata JSON of the recording, or nullptr (geometry then measured from the points).
  /// source_name prefixes errors and log lines.
  CloudScanDecoder(std::shared_ptr<const SensorInfo> sensor, StaggerMode stagger, std::string source_name);

  /// Throws InputError for clouds lidarvo cannot organize (no x/y/z, height 1 without a
  /// metadata-sized width, size changing mid-stream). A height-1 cloud of exactly H*W points
  /// (ouster_example 2018) is read column-major with the metadata's H x W.
  LidarScan decode(const rosbag::PointCloud2& cloud, uint64_t scan_index);

  /// The sensor used (the metadata, or the one synthesized from the first cloud); null before it.
  std::shared_ptr<const SensorInfo> sensor() const { return sensor_; }
  const std::optional<CloudLayout>& layout() const { return layout_; }
  bool range_field_trusted() const { return range_trusted_; }

 private:
  void init_layout(const rosbag::PointCloud2& cloud);
  bool check_range_field(const rosbag::PointCloud2& cloud, const OusterCloudFields& f) const;

  std::shared_ptr<const SensorInfo> sensor_;
  StaggerMode stagger_;
  std::string name_;
  std::optional<CloudLayout> layout_;
  bool range_trusted_ = false;
  bool has_signal_ = false;
  uint32_t cloud_height_ = 0, cloud_width_ = 0;  ///< as the messages declare them
};

}  // namespace lvo::sources
