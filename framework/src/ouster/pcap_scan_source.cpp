#include "lvo/ouster/pcap_scan_source.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>

#include "lvo/ouster/scan_builder.hpp"

namespace lvo::ouster {

PcapScanSource::PcapScanSource(const std::string& pcap_path, std::shared_ptr<const SensorInfo> sensor,
                               const SourceOptions& options)
    : path_(pcap_path),
      sensor_(std::move(sensor)),
      pcap_(pcap_path),
      batcher_(sensor_, options.max_missing_column_fraction, std::filesystem::path(pcap_path).filename().string()),
      lut_(make_xyz_lut(*sensor_)) {}

std::string PcapScanSource::describe() const {
  return "pcap " + std::filesystem::path(path_).filename().string() + " (" + to_string(sensor_->udp_profile) + ", " +
         std::to_string(sensor_->columns_per_frame) + "x" + std::to_string(sensor_->pixels_per_column) + ")";
}

std::optional<RawFrame> PcapScanSource::next_raw() {
  while (ready_.empty() && !at_end_) {
    auto datagram = pcap_.next_udp();
    if (!datagram) {
      at_end_ = true;
      if (auto last = batcher_.flush()) ready_.push_back(std::move(*last));
      report_end();
      break;
    }
    // Port 0 in metadata means "not recorded": rely on size and init_id alone.
    if (sensor_->udp_port_lidar != 0 && datagram->dst_port != sensor_->udp_port_lidar) {
      if (datagram->payload.size() == batcher_.decoder().format().packet_bytes()) {
        ++right_size_other_port_;
        other_port_ = datagram->dst_port;
      }
      continue;
    }
    ++lidar_datagrams_;
    if (!batcher_.add_packet(datagram->payload, ready_) &&
        datagram->payload.size() != batcher_.decoder().format().packet_bytes()) {
      ++wrong_size_;
      last_wrong_size_ = datagram->payload.size();
    }
  }
  if (ready_.empty()) return std::nullopt;
  RawFrame frame = std::move(ready_.front());
  ready_.erase(ready_.begin());
  return frame;
}

std::optional<LidarScan> PcapScanSource::next() {
  auto raw = next_raw();
  if (!raw) return std::nullopt;
  return make_lidar_scan(*raw, sensor_, lut_, scans_emitted_++);
}

void PcapScanSource::report_end() {
  const auto name = std::filesystem::path(path_).filename().string();
  const auto& b = batcher_.stats();
  // Packets on the lidar port that are not lidar packets of this layout (IMU packets may share
  // the port) are normal in small numbers; only say something when nothing was decoded.
  if (b.packets_accepted == 0) {
    spdlog::warn("{}: no lidar packets decoded: {} UDP datagrams on port {}, expected {}-byte {} packets{}{}", name,
                 lidar_datagrams_, sensor_->udp_port_lidar, batcher_.decoder().format().packet_bytes(),
                 to_string(sensor_->udp_profile),
                 wrong_size_ ? fmt::format(" (saw {}-byte ones)", last_wrong_size_) : std::string(),
                 b.packets_wrong_init_id ? fmt::format(" ({} had init_id {} instead of {})", b.packets_wrong_init_id,
                                                       b.last_foreign_init_id, sensor_->initialization_id)
                                         : std::string());
    if (right_size_other_port_ > 0)
      spdlog::warn("{}: {} datagrams of exactly that size went to port {}; if they are this sensor's, the "
                   "metadata's udp_port_lidar ({}) does not match the recording",
                   name, right_size_other_port_, other_port_, sensor_->udp_port_lidar);
  }
  const auto& p = pcap_.stats();
  spdlog::debug("{}: {} records, {} fragments -> {} datagrams, {} lidar packets, {} frames ({} dropped)", name,
                p.records, p.fragments, p.reassembled, b.packets_accepted, b.frames_emitted, b.frames_dropped);
}

}  // namespace lvo::ouster
