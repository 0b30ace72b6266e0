#pragma once
// Writer of classic libpcap captures (microsecond, little-endian, LINKTYPE_ETHERNET) of UDP
// datagrams over IPv4, fragmented at the Ethernet MTU as on the wire: a 128-beam Ouster lidar
// packet (~25 kB) becomes ~17 IPv4 fragments, which pcap_file's reassembler puts back together.
#include <cstdint>
#include <fstream>
#include <span>
#include <string>
#include <vector>

namespace lvo::ouster {

struct PcapWriterOptions {
  uint32_t src_ip = 0xA9FE0002;  ///< 169.254.0.2 (a sensor's link-local address)
  uint32_t dst_ip = 0xA9FE0001;  ///< 169.254.0.1 (the host)
  int mtu_bytes = 1500;          ///< IP datagram bytes per Ethernet frame (header included)
  uint8_t ttl = 64;
};

class PcapWriter {
 public:
  /// Creates (truncates) `path` and writes the global header. Throws InputError naming the
  /// file if it cannot be created, or if the MTU leaves no room for a fragment (< 68 bytes).
  PcapWriter(const std::string& path, const PcapWriterOptions& options = {});
  ~PcapWriter();
  PcapWriter(const PcapWriter&) = delete;
  PcapWriter& operator=(const PcapWriter&) = delete;

  /// One UDP datagram captured at `timestamp_ns` (unix or sensor time; pcap keeps microseconds).
  /// Split into IPv4 fragments when it does not fit the MTU; each fragment is one record.
  /// Throws InputError for payloads above 65507 bytes (the IPv4 limit) or on a write error.
  void write_udp(int64_t timestamp_ns, uint16_t src_port, uint16_t dst_port, std::span<const uint8_t> payload);

  /// Flushes and closes; throws InputError if the data did not reach the file. Idempotent.
  void close();

  uint64_t records() const { return records_; }
  uint64_t datagrams() const { return datagrams_; }
  const std::string& path() const { return path_; }

 private:
  void write_record(int64_t timestamp_ns, std::span<const uint8_t> frame);

  std::string path_;
  PcapWriterOptions options_;
  std::ofstream out_;
  std::vector<char> stream_buffer_;
  std::vector<uint8_t> udp_;    ///< UDP header + payload of the datagram being written
  std::vector<uint8_t> frame_;  ///< one Ethernet frame
  uint16_t next_ip_id_ = 1;
  uint64_t records_ = 0, datagrams_ = 0;
};

/// RFC 1071 Internet checksum of `bytes` (with an initial partial sum, for pseudo-headers).
uint16_t internet_checksum(std::span<const uint8_t> bytes, uint32_t initial_sum = 0);

}  // namespace lvo::ouster
