#include "lvo/ouster/pcap_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "lvo/errors.hpp"

namespace lvo::ouster {
namespace {

constexpr std::size_t kEthernetHeader = 14, kIpHeader = 20, kUdpHeader = 8;
constexpr std::size_t kMaxUdpPayload = 65535 - kIpHeader - kUdpHeader;

void put_le32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
void put_le16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
}
void put_be16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v >> 8);
  p[1] = static_cast<uint8_t>(v);
}
void put_be32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (24 - 8 * i));
}

// Locally administered MACs: the capture does not pretend to come from a real vendor's NIC.
constexpr uint8_t kDstMac[6] = {0x02, 0x00, 0x00, 0x00, 0x00, 0x01};
constexpr uint8_t kSrcMac[6] = {0x02, 0x00, 0x00, 0x00, 0x00, 0x02};

}  // namespace

uint16_t internet_checksum(std::span<const uint8_t> bytes, uint32_t initial_sum) {
  uint64_t sum = initial_sum;
  std::size_t i = 0;
  for (; i + 1 < bytes.size(); i += 2) sum += (uint32_t{bytes[i]} << 8) | bytes[i + 1];
  if (i < bytes.size()) sum += uint32_t{bytes[i]} << 8;
  while (sum >> 16) sum = (sum & 0xFFFF) + (sum >> 16);
  return static_cast<uint16_t>(~sum & 0xFFFF);
}

PcapWriter::PcapWriter(const std::string& path, const PcapWriterOptions& options)
    : path_(path), options_(options), stream_buffer_(1 << 20) {
  if (options_.mtu_bytes < 68 || options_.mtu_bytes > 65535)
    throw InputError(path + ": pcap writer MTU " + std::to_string(options_.mtu_bytes) + " is outside 68..65535");
  out_.rdbuf()->pubsetbuf(stream_buffer_.data(), static_cast<std::streamsize>(stream_buffer_.size()));
  out_.open(path, std::ios::binary | std::ios::trunc);
  if (!out_) throw InputError(path + ": cannot create pcap file: " + std::strerror(errno));
  uint8_t header[24] = {};
  put_le32(header, 0xA1B2C3D4);  // microsecond timestamps, written in our (little-endian) order
  put_le16(header + 4, 2);
  put_le16(header + 6, 4);
  put_le32(header + 16, 65535);  // snap length: every record is at most one MTU frame anyway
  put_le32(header + 20, 1);      // LINKTYPE_ETHERNET
  out_.write(reinterpret_cast<const char*>(header), sizeof header);
  if (!out_) throw InputError(path + ": write failed");
}

PcapWriter::~PcapWriter() {
  if (out_.is_open()) out_.close();  // errors surface only through an explicit close()
}

void PcapWriter::close() {
  if (!out_.is_open()) return;
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok || !out_) throw InputError(path_ + ": write failed (disk full?)");
}

void PcapWriter::write_record(int64_t timestamp_ns, std::span<const uint8_t> frame) {
  const int64_t us = std::max<int64_t>(0, timestamp_ns) / 1000;
  uint8_t rh[16];
  put_le32(rh, static_cast<uint32_t>(us / 1'000'000));
  put_le32(rh + 4, static_cast<uint32_t>(us % 1'000'000));
  put_le32(rh + 8, static_cast<uint32_t>(frame.size()));
  put_le32(rh + 12, static_cast<uint32_t>(frame.size()));
  out_.write(reinterpret_cast<const char*>(rh), sizeof rh);
  out_.write(reinterpret_cast<const char*>(frame.data()), static_cast<std::streamsize>(frame.size()));
  if (!out_) throw InputError(path_ + ": write failed (disk full?)");
  ++records_;
}

void PcapWriter::write_udp(int64_t timestamp_ns, uint16_t src_port, uint16_t dst_port,
                           std::span<const uint8_t> payload) {
  if (!out_.is_open()) throw InputError(path_ + ": pcap writer already closed");
  if (payload.size() > kMaxUdpPayload)
    throw InputError(path_ + ": UDP payload of " + std::to_string(payload.size()) + " bytes exceeds the IPv4 limit " +
                     std::to_string(kMaxUdpPayload));
  // The UDP datagram, checksummed over the IPv4 pseudo-header as a real stack does.
  udp_.resize(kUdpHeader + payload.size());
  put_be16(udp_.data(), src_port);
  put_be16(udp_.data() + 2, dst_port);
  put_be16(udp_.data() + 4, static_cast<uint16_t>(udp_.size()));
  put_be16(udp_.data() + 6, 0);
  std::copy(payload.begin(), payload.end(), udp_.begin() + kUdpHeader);
  const uint32_t pseudo = (options_.src_ip >> 16) + (options_.src_ip & 0xFFFF) + (options_.dst_ip >> 16) +
                          (options_.dst_ip & 0xFFFF) + 17 + static_cast<uint32_t>(udp_.size());
  uint16_t udp_sum = internet_checksum(udp_, pseudo);
  if (udp_sum == 0) udp_sum = 0xFFFF;  // 0 means "no checksum" in UDP over IPv4
  put_be16(udp_.data() + 6, udp_sum);

  // Fragments carry a multiple of 8 bytes each (the offset field counts 8-byte units).
  const std::size_t max_fragment = (static_cast<std::size_t>(options_.mtu_bytes) - kIpHeader) / 8 * 8;
  const uint16_t id = next_ip_id_++;
  for (std::size_t offset = 0; offset < udp_.size(); offset += max_fragment) {
    const std::size_t len = std::min(max_fragment, udp_.size() - offset);
    const bool more = offset + len < udp_.size();
    frame_.assign(kEthernetHeader + kIpHeader + len, 0);
    std::copy(std::begin(kDstMac), std::end(kDstMac), frame_.begin());
    std::copy(std::begin(kSrcMac), std::end(kSrcMac), frame_.begin() + 6);
    put_be16(frame_.data() + 12, 0x0800);
    uint8_t* ip = frame_.data() + kEthernetHeader;
    ip[0] = 0x45;
    put_be16(ip + 2, static_cast<uint16_t>(kIpHeader + len));
    put_be16(ip + 4, id);
    put_be16(ip + 6, static_cast<uint16_t>((more ? 0x2000 : 0) | (offset / 8)));
    ip[8] = options_.ttl;
    ip[9] = 17;
    put_be32(ip + 12, options_.src_ip);
    put_be32(ip + 16, options_.dst_ip);
    put_be16(ip + 10, internet_checksum({ip, kIpHeader}));
    std::copy(udp_.begin() + static_cast<std::ptrdiff_t>(offset),
              udp_.begin() + static_cast<std::ptrdiff_t>(offset + len), ip + kIpHeader);
    write_record(timestamp_ns, frame_);
  }
  ++datagrams_;
}

}  // namespace lvo::ouster
