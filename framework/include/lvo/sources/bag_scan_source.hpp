#pragma once
// lvo::ScanSource over a ROS1 bag: one topic of sensor_msgs/PointCloud2 (Ouster driver clouds)
// or of ouster_ros/PacketMsg (raw lidar packets, decoded with the same code as pcaps). Metadata:
// SourceOptions::metadata_path, else the bag's std_msgs/String metadata topic, else (clouds
// only) estimated from the points.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lvo/ouster/scan_batcher.hpp"
#include "lvo/ouster/xyz_lut.hpp"
#include "lvo/rosbag/bag_reader.hpp"
#include "lvo/scan_source.hpp"
#include "lvo/sources/cloud_scan.hpp"

namespace lvo::sources {

/// The topic a bag source reads: `requested` if non-empty (must exist), else the first
/// sensor_msgs/PointCloud2 topic, else the first ouster_ros/PacketMsg lidar-packet topic.
/// Throws InputError listing the bag's topics when nothing fits.
const rosbag::Connection& choose_bag_topic(const rosbag::BagReader& bag, const std::string& requested);

/// The sensor metadata JSON text from the bag (a std_msgs/String topic named ".../metadata"), if any.
std::optional<std::string> read_bag_metadata(rosbag::BagReader& bag);

/// Metadata for a bag source: options.metadata_path if set, else the bag's metadata topic, else
/// <bag stem>.json if it exists; nullptr if none.
std::shared_ptr<const SensorInfo> bag_sensor_info(rosbag::BagReader& bag, const SourceOptions& options);

class BagCloudSource : public ScanSource {
 public:
  BagCloudSource(std::unique_ptr<rosbag::BagReader> bag, const rosbag::Connection& topic,
                 std::shared_ptr<const SensorInfo> sensor, const SourceOptions& options);
  std::optional<LidarScan> next() override;
  std::shared_ptr<const SensorInfo> sensor() const override;
  std::string describe() const override;
  const rosbag::BagReader& bag() const { return *bag_; }

 private:
  std::unique_ptr<rosbag::BagReader> bag_;
  std::string topic_;
  std::shared_ptr<const SensorInfo> metadata_;
  CloudScanDecoder decoder_;
  uint64_t messages_ = 0;
};

class BagPacketSource : public ScanSource {
 public:
  /// Throws InputError when sensor is null (packets cannot be decoded without metadata).
  BagPacketSource(std::unique_ptr<rosbag::BagReader> bag, const rosbag::Connection& topic,
                  std::shared_ptr<const SensorInfo> sensor, const SourceOptions& options);
  std::optional<LidarScan> next() override;
  std::shared_ptr<const SensorInfo> sensor() const override { return sensor_; }
  std::string describe() const override;
  /// Next complete staggered frame (what next() converts), or nullopt.
  std::optional<ouster::RawFrame> next_raw();
  const ouster::BatcherStats& batcher_stats() const { return batcher_.stats(); }

 private:
  std::unique_ptr<rosbag::BagReader> bag_;
  std::string topic_;
  std::shared_ptr<const SensorInfo> sensor_;
  ouster::ScanBatcher batcher_;
  ouster::XyzLut lut_;
  std::vector<ouster::RawFrame> ready_;
  bool at_end_ = false;
  uint64_t scans_ = 0, messages_ = 0, short_packets_ = 0;
};

/// Opens a bag as a scan source (topic and type chosen as above).
std::unique_ptr<ScanSource> open_bag_source(const std::string& path, const SourceOptions& options);

}  // namespace lvo::sources
