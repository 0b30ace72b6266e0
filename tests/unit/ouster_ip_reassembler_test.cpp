// IPv4 fragment reassembly: order independence, duplicates, timeout, bounded memory.
#include <gtest/gtest.h>

#include <numeric>

#include "lvo/ouster/ip_reassembler.hpp"

using lvo::ouster::IpReassembler;
using lvo::ouster::Ipv4Fragment;

namespace {
std::vector<uint8_t> datagram(std::size_t n) {
  std::vector<uint8_t> d(n);
  std::iota(d.begin(), d.end(), uint8_t{0});
  return d;
}

Ipv4Fragment piece(const std::vector<uint8_t>& d, std::size_t at, std::size_t len, uint16_t id, int64_t t_ns) {
  Ipv4Fragment f;
  f.src_ip = 0x0A000001;
  f.dst_ip = 0x0A000002;
  f.identification = id;
  f.protocol = 17;
  f.offset_bytes = static_cast<uint32_t>(at);
  f.more_fragments = at + len < d.size();
  f.timestamp_ns = t_ns;
  f.data = std::span<const uint8_t>(d.data() + at, len);
  return f;
}
}  // namespace

TEST(OusterIpReassembler, AnyOrderAndDuplicatesGiveTheDatagram) {
  const auto d = datagram(4000);
  IpReassembler r;
  EXPECT_FALSE(r.add(piece(d, 2960, 1040, 7, 0)));  // last first
  EXPECT_FALSE(r.add(piece(d, 0, 1480, 7, 0)));
  EXPECT_FALSE(r.add(piece(d, 0, 1480, 7, 0)));  // duplicate
  auto whole = r.add(piece(d, 1480, 1480, 7, 0));
  ASSERT_TRUE(whole);
  EXPECT_EQ(*whole, d);
  EXPECT_EQ(r.pending(), 0u);
}

TEST(OusterIpReassembler, IncompleteDatagramsTimeOutAndMemoryIsBounded) {
  const auto d = datagram(3000);
  IpReassembler r(2'000'000'000, 4);
  EXPECT_FALSE(r.add(piece(d, 0, 1480, 1, 0)));  // its tail never comes
  // 2.5 s later another datagram: the first one is given up, the new one completes.
  EXPECT_FALSE(r.add(piece(d, 0, 1480, 2, 2'500'000'000)));
  EXPECT_EQ(r.expired(), 1u);
  EXPECT_TRUE(r.add(piece(d, 1480, 1520, 2, 2'500'000'000)));
  // The tail of datagram 1 arriving late starts a new (never completed) entry, not a wrong datagram.
  EXPECT_FALSE(r.add(piece(d, 1480, 1520, 1, 2'600'000'000)));
  for (uint16_t id = 10; id < 100; ++id) r.add(piece(d, 0, 1480, id, 2'700'000'000));
  EXPECT_LE(r.pending(), 4u);
  // A fragment reaching past 65535 bytes is not a legal IPv4 datagram.
  std::vector<uint8_t> big(2000);
  Ipv4Fragment f = piece(big, 0, 2000, 500, 2'700'000'000);
  f.offset_bytes = 65000;
  EXPECT_FALSE(r.add(f));
}
