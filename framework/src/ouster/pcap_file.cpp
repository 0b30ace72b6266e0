#include "lvo/ouster/pcap_file.hpp"

#include <spdlog/spdlog.h>

#include <cstring>

#include "lvo/errors.hpp"

namespace lvo::ouster {
namespace {

constexpr uint32_t kMagicMicro = 0xA1B2C3D4;
constexpr uint32_t kMagicNano = 0xA1B23C4D;
constexpr uint32_t kMagicPcapNg = 0x0A0D0D0A;

// Link-layer header types (tcpdump.org/linktypes.html).
constexpr uint32_t kLinkNull = 0, kLinkEthernet = 1, kLinkRaw = 101, kLinkLinuxSll = 113,
                   kLinkIpv4 = 228, kLinkLinuxSll2 = 276;

// Larger records than this cannot come from a sane capture; reading them would just eat memory.
constexpr uint32_t kMaxRecordBytes = 16u << 20;

uint16_t be16(const uint8_t* p) { return static_cast<uint16_t>((p[0] << 8) | p[1]); }
uint32_t be32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}
uint32_t le32(const uint8_t* p) {
  return (uint32_t{p[3]} << 24) | (uint32_t{p[2]} << 16) | (uint32_t{p[1]} << 8) | uint32_t{p[0]};
}

/// Counts a skipped record under `reason` and yields "no datagram".
std::nullopt_t skip(uint64_t& reason) {
  ++reason;
  return std::nullopt;
}

}  // namespace

CaptureMagic detect_capture_magic(const uint8_t* bytes, std::size_t size) {
  if (size < 4) return CaptureMagic::Unknown;
  const uint32_t le = le32(bytes), be = be32(bytes);
  for (uint32_t m : {le, be})
    if (m == kMagicMicro || m == kMagicNano) return CaptureMagic::Pcap;
  if (le == kMagicPcapNg) return CaptureMagic::PcapNg;
  return CaptureMagic::Unknown;
}

uint32_t PcapFile::u32(const uint8_t* p) const { return swapped_ ? be32(p) : le32(p); }

PcapFile::PcapFile(const std::string& path) : path_(path), in_(path, std::ios::binary) {
  if (!in_) throw InputError(path + ": cannot open file for reading");
  uint8_t header[24];
  in_.read(reinterpret_cast<char*>(header), sizeof header);
  const auto got = static_cast<std::size_t>(in_.gcount());
  const CaptureMagic magic = detect_capture_magic(header, got);
  if (magic == CaptureMagic::PcapNg)
    throw InputError(path + ": is a pcapng capture; only classic pcap is supported (convert with "
                            "'editcap -F pcap in.pcapng out.pcap')");
  if (magic == CaptureMagic::Unknown)
    throw InputError(path + ": not a pcap file (unknown magic number); expected a libpcap capture starting with "
                            "a1b2c3d4 or a1b23c4d");
  if (got < sizeof header)
    throw InputError(path + ": pcap global header is truncated (" + std::to_string(got) + " of 24 bytes)");
  const uint32_t m = le32(header);
  swapped_ = !(m == kMagicMicro || m == kMagicNano);
  nanoseconds_ = u32(header) == kMagicNano;
  snap_length_ = u32(header + 16);
  link_type_ = u32(header + 20) & 0x0FFFFFFF;  // upper bits carry FCS info
  offset_ = 24;
  switch (link_type_) {
    case kLinkNull: case kLinkEthernet: case kLinkRaw: case kLinkLinuxSll: case kLinkIpv4: case kLinkLinuxSll2:
      break;
    default:
      throw InputError(path + ": pcap link type " + std::to_string(link_type_) +
                       " is not supported; expected Ethernet (1), Linux cooked (113/276), raw IPv4 (101/228) or "
                       "loopback (0)");
  }
}

bool PcapFile::read_record(std::vector<uint8_t>& data, int64_t& timestamp_ns) {
  uint8_t rh[16];
  in_.read(reinterpret_cast<char*>(rh), sizeof rh);
  const auto got = static_cast<std::size_t>(in_.gcount());
  if (got == 0) return false;
  if (got < sizeof rh) {
    stats_.truncated_at_end = true;
    spdlog::warn("{}: last pcap record header is cut off at byte {}; stopping there", path_, offset_);
    return false;
  }
  const uint32_t seconds = u32(rh), fraction = u32(rh + 4), incl = u32(rh + 8);
  if (incl > kMaxRecordBytes)
    throw InputError(path_ + ": corrupt pcap record at byte " + std::to_string(offset_) + " (claims " +
                     std::to_string(incl) + " bytes; expected at most the snap length " +
                     std::to_string(snap_length_) + ")");
  data.resize(incl);
  in_.read(reinterpret_cast<char*>(data.data()), incl);
  if (static_cast<uint32_t>(in_.gcount()) < incl) {
    stats_.truncated_at_end = true;
    spdlog::warn("{}: last pcap record (byte {}) is cut off: {} of {} bytes; stopping there", path_, offset_,
                 in_.gcount(), incl);
    return false;
  }
  offset_ += 16 + uint64_t{incl};
  timestamp_ns = int64_t{seconds} * 1'000'000'000 + int64_t{fraction} * (nanoseconds_ ? 1 : 1000);
  ++stats_.records;
  return true;
}

std::optional<UdpDatagram> PcapFile::next_udp() {
  int64_t ts = 0;
  while (read_record(record_, ts))
    if (auto d = parse_frame(record_, ts)) return d;
  return std::nullopt;
}

std::optional<UdpDatagram> PcapFile::parse_frame(const std::vector<uint8_t>& frame, int64_t timestamp_ns) {
  const std::size_t n = frame.size();
  const uint8_t* p = frame.data();
  std::size_t ip = 0;
  uint32_t ethertype = 0x0800;
  switch (link_type_) {
    case kLinkEthernet:
      if (n < 14) return skip(stats_.malformed);
      ethertype = be16(p + 12);
      ip = 14;
      while ((ethertype == 0x8100 || ethertype == 0x88A8) && ip + 4 <= n) {  // VLAN tags
        ethertype = be16(p + ip + 2);
        ip += 4;
      }
      break;
    case kLinkLinuxSll:
      if (n < 16) return skip(stats_.malformed);
      ethertype = be16(p + 14);
      ip = 16;
      break;
    case kLinkLinuxSll2:
      if (n < 20) return skip(stats_.malformed);
      ethertype = be16(p);
      ip = 20;
      break;
    case kLinkNull: {
      if (n < 4) return skip(stats_.malformed);
      const uint32_t family = le32(p) == 2 || be32(p) == 2 ? 2 : 0;  // AF_INET in host byte order
      ethertype = family == 2 ? 0x0800 : 0;
      ip = 4;
      break;
    }
    default:  // raw IPv4
      break;
  }
  if (ethertype != 0x0800 || ip + 20 > n || (p[ip] >> 4) != 4) return skip(stats_.non_ipv4);
  const std::size_t ihl = static_cast<std::size_t>(p[ip] & 0x0F) * 4;
  const std::size_t total = be16(p + ip + 2);
  if (ihl < 20 || total < ihl) return skip(stats_.malformed);
  if (ip + total > n) return skip(stats_.malformed);  // cut by the snap length
  const uint16_t flags_offset = be16(p + ip + 6);
  const bool more = flags_offset & 0x2000;
  const uint32_t frag_offset = uint32_t{flags_offset & 0x1FFFu} * 8;
  const uint8_t protocol = p[ip + 9];
  const uint32_t src = be32(p + ip + 12), dst = be32(p + ip + 16);
  std::span<const uint8_t> body(p + ip + ihl, total - ihl);

  std::vector<uint8_t> joined;
  if (more || frag_offset != 0) {
    ++stats_.fragments;
    auto whole = reassembler_.add({src, dst, be16(p + ip + 4), protocol, frag_offset, more, timestamp_ns, body});
    if (!whole) return std::nullopt;
    ++stats_.reassembled;
    joined = std::move(*whole);
    body = joined;
  }
  if (protocol != 17) return skip(stats_.non_udp);
  if (body.size() < 8) return skip(stats_.malformed);
  const std::size_t udp_len = be16(body.data() + 4);
  if (udp_len < 8 || udp_len > body.size()) return skip(stats_.malformed);
  UdpDatagram d;
  d.timestamp_ns = timestamp_ns;
  d.src_ip = src;
  d.dst_ip = dst;
  d.src_port = be16(body.data());
  d.dst_port = be16(body.data() + 2);
  d.payload.assign(body.begin() + 8, body.begin() + static_cast<std::ptrdiff_t>(udp_len));
  return d;
}

}  // namespace lvo::ouster
