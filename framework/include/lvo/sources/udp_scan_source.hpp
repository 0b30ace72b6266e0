#pragma once
// Live Ouster sensor over UDP: `udp://HOST:PORT` (bind address and lidar port) + metadata JSON.
// A receiver thread drains the socket into the same ScanBatcher the pcap path uses, so the kernel
// buffer never fills while the pipeline works; completed frames wait in a bounded queue. When the
// pipeline falls behind, the oldest queued frame is dropped and counted ("not keeping up").
// Ctrl-C (SIGINT) makes next() return nullopt, so the runner flushes its outputs and exits
// normally; a second Ctrl-C kills the process as usual.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "lvo/ouster/scan_batcher.hpp"
#include "lvo/ouster/xyz_lut.hpp"
#include "lvo/scan_source.hpp"

namespace lvo::sources {

struct UdpEndpoint {
  std::string host;  ///< IPv4 address to bind ("0.0.0.0" = all)
  uint16_t port = 0; ///< 0 = any free port (see UdpScanSource::port())
};
/// Parses "udp://HOST:PORT" (HOST may be empty or '*' for 0.0.0.0). Throws ConfigError.
UdpEndpoint parse_udp_url(const std::string& url);

struct LiveStats {
  uint64_t datagrams = 0;            ///< received on the socket
  uint64_t wrong_size = 0;           ///< not a lidar packet of the metadata's layout
  uint64_t kernel_drops = 0;         ///< datagrams the kernel dropped (socket buffer full, SO_RXQ_OVFL)
  uint64_t missing_packets = 0;      ///< lidar packets missing from delivered frames (lost on the way)
  uint64_t frames_completed = 0;
  uint64_t frames_skipped_behind = 0;  ///< dropped because the pipeline was behind
  uint64_t frames_delivered = 0;
  double latency_ms_sum = 0, latency_ms_max = 0;  ///< frame complete -> handed to the pipeline
};

class UdpScanSource : public ScanSource {
 public:
  /// Binds the socket (throws InputError naming the address on failure) and starts receiving.
  UdpScanSource(const std::string& url, std::shared_ptr<const SensorInfo> sensor, const SourceOptions& options,
                std::size_t max_queued_frames = 16);
  ~UdpScanSource() override;

  std::optional<LidarScan> next() override;
  std::shared_ptr<const SensorInfo> sensor() const override { return sensor_; }
  std::string describe() const override;

  uint16_t port() const { return port_; }
  LiveStats stats() const;
  /// Ends the stream as Ctrl-C does (for tests and embedding).
  void stop() { stop_requested_ = true; }

 private:
  struct Pending {
    ouster::RawFrame frame;
    std::chrono::steady_clock::time_point completed;
  };
  void receive_loop();
  void enqueue(ouster::RawFrame&& frame);
  void report(bool final_report);

  std::string url_;
  std::shared_ptr<const SensorInfo> sensor_;
  ouster::ScanBatcher batcher_;  ///< receiver thread only
  ouster::XyzLut lut_;
  double idle_timeout_s_;
  std::size_t max_queued_;
  int fd_ = -1;
  uint16_t port_ = 0;

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Pending> queue_;
  bool receiver_done_ = false;
  LiveStats stats_;
  std::atomic<bool> stop_requested_{false};
  std::thread thread_;
  uint64_t scans_ = 0;
  std::chrono::steady_clock::time_point last_report_;
};

std::unique_ptr<ScanSource> open_udp_source(const std::string& url, const SourceOptions& options);

/// True once SIGINT arrived while a live source was open (cleared when one opens).
bool interrupted();

}  // namespace lvo::sources
