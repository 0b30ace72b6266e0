#pragma once
// IPv4 fragment reassembly. Ouster lidar packets exceed the Ethernet MTU, so in a pcap they
// arrive as fragments; incomplete datagrams are discarded after a timeout (SDK uses 2 s).
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <tuple>
#include <vector>

namespace lvo::ouster {

struct Ipv4Fragment {
  uint32_t src_ip = 0, dst_ip = 0;
  uint16_t identification = 0;
  uint8_t protocol = 0;
  uint32_t offset_bytes = 0;   ///< fragment offset * 8
  bool more_fragments = false;
  int64_t timestamp_ns = 0;    ///< capture time, drives the timeout
  std::span<const uint8_t> data;  ///< IP payload bytes of this fragment
};

class IpReassembler {
 public:
  explicit IpReassembler(int64_t timeout_ns = 2'000'000'000, std::size_t max_pending = 256);

  /// Adds a fragment; returns the whole IP payload once every byte of the datagram arrived.
  /// Overlapping or duplicate fragments overwrite; an oversize datagram (> 65535) is dropped.
  std::optional<std::vector<uint8_t>> add(const Ipv4Fragment& fragment);

  std::size_t pending() const { return pending_.size(); }
  uint64_t expired() const { return expired_; }  ///< datagrams given up (timeout or overflow)

 private:
  using Key = std::tuple<uint32_t, uint32_t, uint16_t, uint8_t>;
  struct Pending {
    int64_t first_seen_ns = 0;
    std::vector<uint8_t> bytes;
    std::map<uint32_t, uint32_t> ranges;  ///< start -> end (exclusive) of received bytes
    std::optional<uint32_t> total_bytes;  ///< known once the last fragment (MF = 0) arrived
  };
  void expire(int64_t now_ns);
  static bool complete(const Pending& p);

  int64_t timeout_ns_;
  std::size_t max_pending_;
  std::map<Key, Pending> pending_;
  uint64_t expired_ = 0;
};

}  // namespace lvo::ouster
