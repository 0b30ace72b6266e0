#pragma once
// lvo::ScanSource over a pcap of Ouster lidar packets plus its metadata JSON.
#include <memory>
#include <optional>
#include <string>

#include "lvo/ouster/pcap_file.hpp"
#include "lvo/ouster/scan_batcher.hpp"
#include "lvo/ouster/xyz_lut.hpp"
#include "lvo/scan_source.hpp"

namespace lvo::ouster {

class PcapScanSource : public ScanSource {
 public:
  /// Throws InputError if the pcap cannot be opened or the sensor's profile has no layout.
  PcapScanSource(const std::string& pcap_path, std::shared_ptr<const SensorInfo> sensor,
                 const SourceOptions& options);

  std::optional<LidarScan> next() override;
  std::shared_ptr<const SensorInfo> sensor() const override { return sensor_; }
  std::string describe() const override;

  /// Next complete frame as STAGGERED packet fields (what next() destaggers), or nullopt.
  std::optional<RawFrame> next_raw();

  const PcapStats& pcap_stats() const { return pcap_.stats(); }
  const BatcherStats& batcher_stats() const { return batcher_.stats(); }
  uint64_t lidar_datagrams() const { return lidar_datagrams_; }  ///< on the lidar port, any size

 private:
  void report_end();

  std::string path_;
  std::shared_ptr<const SensorInfo> sensor_;
  PcapFile pcap_;
  ScanBatcher batcher_;
  XyzLut lut_;
  std::vector<RawFrame> ready_;
  bool at_end_ = false;
  uint64_t scans_emitted_ = 0;
  uint64_t lidar_datagrams_ = 0;
  uint64_t wrong_size_ = 0;
  std::size_t last_wrong_size_ = 0;
  uint64_t right_size_other_port_ = 0;  ///< lidar-sized datagrams on another port (for the hint)
  uint16_t other_port_ = 0;
};

}  // namespace lvo::ouster
