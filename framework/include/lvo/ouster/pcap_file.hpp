#pragma once
// Hand-written reader of classic libpcap files (no libpcap): both byte orders, microsecond and
// nanosecond variants, Ethernet (with VLAN tags), Linux cooked v1/v2, raw IPv4 and BSD
// loopback link types; IPv4 + UDP parsing with fragment reassembly. pcapng is rejected.
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "lvo/ouster/ip_reassembler.hpp"

namespace lvo::ouster {

struct UdpDatagram {
  int64_t timestamp_ns = 0;  ///< capture time of the last fragment
  uint32_t src_ip = 0, dst_ip = 0;
  uint16_t src_port = 0, dst_port = 0;
  std::vector<uint8_t> payload;
};

/// What kind of capture the first 4 bytes announce.
enum class CaptureMagic { Pcap, PcapNg, Unknown };
CaptureMagic detect_capture_magic(const uint8_t* bytes, std::size_t size);

struct PcapStats {
  uint64_t records = 0;
  uint64_t non_ipv4 = 0;          ///< ARP, IPv6, unknown link payloads
  uint64_t non_udp = 0;
  uint64_t malformed = 0;         ///< bad IP/UDP headers, records cut by the snap length
  uint64_t fragments = 0;         ///< IPv4 fragments fed to the reassembler
  uint64_t reassembled = 0;       ///< datagrams rebuilt from fragments
  bool truncated_at_end = false;  ///< the last record was cut off (copy interrupted?)
};

class PcapFile {
 public:
  /// Opens and validates the global header. Throws InputError naming the file if it cannot be
  /// read, is pcapng, has an unknown magic or an unsupported link type.
  explicit PcapFile(const std::string& path);

  /// Next UDP datagram (fragments reassembled), or nullopt at the end of the file.
  std::optional<UdpDatagram> next_udp();

  const PcapStats& stats() const { return stats_; }
  uint32_t link_type() const { return link_type_; }
  bool nanosecond_timestamps() const { return nanoseconds_; }
  const std::string& path() const { return path_; }

 private:
  bool read_record(std::vector<uint8_t>& data, int64_t& timestamp_ns);
  std::optional<UdpDatagram> parse_frame(const std::vector<uint8_t>& frame, int64_t timestamp_ns);
  uint32_t u32(const uint8_t* p) const;

  std::string path_;
  std::ifstream in_;
  bool swapped_ = false;
  bool nanoseconds_ = false;
  uint32_t link_type_ = 0;
  uint32_t snap_length_ = 0;
  uint64_t offset_ = 0;  ///< file offset of the next record, for error messages
  PcapStats stats_;
  IpReassembler reassembler_;
  std::vector<uint8_t> record_;
};

}  // namespace lvo::ouster
