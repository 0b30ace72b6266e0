// pcap_writer: datagrams of every size come back byte for byte through pcap_file (IPv4
// fragments reassembled), with valid IP and UDP checksums; bad input fails with InputError.
#include <fstream>
#include <vector>

#include <gtest/gtest.h>

#include "lvo/errors.hpp"
#include "lvo/ouster/pcap_file.hpp"
#include "lvo/ouster/pcap_writer.hpp"
#include "lvo/sim/random.hpp"
#include "support/test_data.hpp"

namespace {

using namespace lvo::ouster;

std::vector<uint8_t> random_bytes(std::size_t n, uint64_t seed) {
  lvo::sim::KeyedRng rng(seed);
  std::vector<uint8_t> v(n);
  for (uint8_t& b : v) b = static_cast<uint8_t>(rng.next_u64());
  return v;
}

std::size_t fragments_for(std::size_t payload) { return (payload + 8 + 1479) / 1480; }

TEST(PcapWriter, DatagramsOfEverySizeComeBackThroughTheReader) {
  lvo::test::TempDir dir("lvo_pcap_writer");
  const std::string path = (dir.path() / "x.pcap").string();
  const std::vector<std::size_t> sizes = {0, 1, 1471, 1472, 1473, 2952, 24832, 65507};
  std::size_t expected_records = 0;
  {
    PcapWriter w(path);
    for (std::size_t i = 0; i < sizes.size(); ++i) {
      w.write_udp(1'717'200'000'000'000'000 + static_cast<int64_t>(i) * 1'234'567, 7502, static_cast<uint16_t>(7502 + i),
                  random_bytes(sizes[i], i));
      expected_records += fragments_for(sizes[i]);
    }
    w.close();
    EXPECT_EQ(w.records(), expected_records);
    EXPECT_EQ(w.datagrams(), sizes.size());
  }
  PcapFile pcap(path);
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    auto d = pcap.next_udp();
    ASSERT_TRUE(d.has_value()) << "datagram " << i;
    EXPECT_EQ(d->payload, random_bytes(sizes[i], i)) << "datagram " << i;
    EXPECT_EQ(d->dst_port, 7502 + i);
    EXPECT_EQ(d->src_port, 7502);
    EXPECT_EQ(d->src_ip, 0xA9FE0002u);
    // pcap keeps microseconds.
    EXPECT_EQ(d->timestamp_ns, (1'717'200'000'000'000'000 + static_cast<int64_t>(i) * 1'234'567) / 1000 * 1000);
  }
  EXPECT_FALSE(pcap.next_udp().has_value());
  EXPECT_EQ(pcap.stats().records, expected_records);
  EXPECT_EQ(pcap.stats().malformed, 0u);
}

TEST(PcapWriter, EveryFrameHasValidChecksumsAndFitsTheMtu) {
  lvo::test::TempDir dir("lvo_pcap_writer");
  const std::string path = (dir.path() / "x.pcap").string();
  const auto payload = random_bytes(5000, 9);
  {
    PcapWriter w(path);
    w.write_udp(0, 1000, 2000, payload);
    w.write_udp(0, 1000, 2000, random_bytes(100, 10));
    w.close();
  }
  std::ifstream in(path, std::ios::binary);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t off = 24, frames = 0;
  while (off + 16 <= bytes.size()) {
    const uint32_t len = bytes[off + 8] | (bytes[off + 9] << 8) | (bytes[off + 10] << 16) | (uint32_t(bytes[off + 11]) << 24);
    const uint8_t* eth = bytes.data() + off + 16;
    const uint8_t* ip = eth + 14;
    EXPECT_LE(len - 14, 1500u);
    EXPECT_EQ(internet_checksum({ip, 20}), 0) << "IPv4 header checksum of frame " << frames;
    const bool fragmented = ((ip[6] & 0x3F) | ip[7]) != 0;
    if (!fragmented) {  // a whole datagram: verify the UDP checksum with the pseudo-header
      const std::size_t udp_len = (ip[24] << 8) | ip[25];
      const uint32_t pseudo = 0xA9FE + 0x0002 + 0xA9FE + 0x0001 + 17 + static_cast<uint32_t>(udp_len);
      EXPECT_EQ(internet_checksum({ip + 20, udp_len}, pseudo), 0);
    }
    off += 16 + len;
    ++frames;
  }
  EXPECT_EQ(frames, fragments_for(5000) + 1);
  EXPECT_EQ(off, bytes.size());
}

TEST(PcapWriter, FailsCleanly) {
  lvo::test::TempDir dir("lvo_pcap_writer");
  EXPECT_THROW(PcapWriter((dir.path() / "no" / "such" / "dir.pcap").string()), lvo::InputError);
  PcapWriterOptions tiny;
  tiny.mtu_bytes = 40;
  EXPECT_THROW(PcapWriter((dir.path() / "a.pcap").string(), tiny), lvo::InputError);
  PcapWriter w((dir.path() / "b.pcap").string());
  EXPECT_THROW(w.write_udp(0, 1, 2, std::vector<uint8_t>(65508)), lvo::InputError);
  w.close();
  EXPECT_THROW(w.write_udp(0, 1, 2, std::vector<uint8_t>(10)), lvo::InputError);
}

}  // namespace
