// Real sample pcaps -> frame counts; pcap format variants; bad inputs fail cleanly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include "lvo/errors.hpp"
#include "lvo/ouster/metadata_json.hpp"
#include "lvo/ouster/pcap_scan_source.hpp"
#include "lvo/scan_source.hpp"
#include "md5.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;

namespace {

struct Expected {
  std::string metadata;  ///< file name in pcaps/
  int frames, width, height;
};

// Established by decoding every packet of each file (frame ids and measurement ids): the
// 64-packet captures hold exactly one full rotation; the others only a few packets.
const std::map<std::string, Expected> kPcaps = {
    {"OS-0-128-U1_v2.3.0_1024x10.pcap", {"OS-0-128-U1_v2.3.0_1024x10.json", 1, 1024, 128}},
    {"OS-0-32-U1_v2.2.0_1024x10.pcap", {"OS-0-32-U1_v2.2.0_1024x10.json", 1, 1024, 32}},
    {"OS-1-128_767798045_1024x10_20230712_120049.pcap",
     {"OS-1-128_767798045_1024x10_20230712_120049.json", 0, 1024, 128}},  // 128 of 1024 columns
    {"OS-1-128_v2.3.0_1024x10_lb_n3.pcap", {"OS-1-128_v2.3.0_1024x10.json", 3, 1024, 128}},
    {"OS-1-32-G_v2.1.1_1024x10.pcap", {"OS-1-32-G_v2.1.1_1024x10.json", 1, 1024, 32}},
    {"OS-2-128-U1_v2.3.0_1024x10.pcap", {"OS-2-128-U1_v2.3.0_1024x10.json", 1, 1024, 128}},
    {"OS-2-32-U0_v2.0.0_1024x10.pcap", {"OS-2-32-U0_v2.0.0_1024x10.json", 1, 1024, 32}},
    {"crc_test.pcap", {"crc_test.json", 1, 512, 128}},  // + 32 columns of the next frame: dropped
    {"duplicate_id.pcap", {"duplicate_id.json", 0, 1024, 128}},
    {"empty_pcap.pcap", {"empty_pcap.json", 0, 512, 128}},
    {"shot_limiting_test.pcap", {"shot_limiting_test.json", 0, 1024, 128}},
    // Not the same stem, but the metadata the SDK tests pair them with:
    {"windowed_frame1.pcap", {"windowed_frame1_0.json", 1, 512, 128}},  // column_window [1, 256]
    {"windowed_frame2.pcap", {"windowed_frame2_0.json", 1, 512, 128}},  // column_window [370, 85] wraps
    // FW 2.0 LEGACY 64-beam capture with a reduced config (angles + lidar_mode only): fallbacks.
    {"OS-1-64_1024x10_fw20.pcap", {"OS-1-64_sensor_config_reduced.json", 1, 1024, 64}},
};

int count_frames(const fs::path& pcap, const fs::path& meta, int* width = nullptr, int* height = nullptr) {
  lvo::SourceOptions opt;
  opt.metadata_path = meta.string();
  auto src = lvo::open_scan_source(pcap.string(), opt);
  int n = 0;
  while (auto scan = src->next()) {
    ++n;
    if (width) *width = scan->width;
    if (height) *height = scan->height;
  }
  return n;
}

std::vector<uint8_t> read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void write_bytes(const fs::path& p, const std::vector<uint8_t>& b) {
  std::ofstream out(p, std::ios::binary);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

uint32_t le32(const uint8_t* p) { return p[0] | (p[1] << 8) | (p[2] << 16) | (uint32_t{p[3]} << 24); }

void put32(std::vector<uint8_t>& out, uint32_t v, bool big_endian) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * (big_endian ? 3 - i : i))));
}

/// Rewrites a little-endian microsecond Ethernet pcap: optionally big-endian, nanosecond
/// timestamps, and Linux cooked (SLL) instead of Ethernet headers.
std::vector<uint8_t> rewrite_pcap(const std::vector<uint8_t>& in, bool big_endian, bool nanos, bool sll) {
  std::vector<uint8_t> out;
  put32(out, nanos ? 0xA1B23C4D : 0xA1B2C3D4, big_endian);
  out.push_back(0), out.push_back(0), out.push_back(0), out.push_back(0);  // version: unchecked
  put32(out, 0, big_endian);
  put32(out, 0, big_endian);
  put32(out, 262144, big_endian);
  put32(out, sll ? 113 : 1, big_endian);
  for (std::size_t off = 24; off + 16 <= in.size();) {
    const uint32_t sec = le32(&in[off]), usec = le32(&in[off + 4]), incl = le32(&in[off + 8]);
    const uint8_t* frame = &in[off + 16];
    std::vector<uint8_t> link;
    if (sll) {  // 16-byte SLL header: packet type, ARPHRD, addr len, addr[8], protocol
      link = {0, 0, 0, 1, 0, 6, 0, 0, 0, 0, 0, 0, 0, 0, frame[12], frame[13]};
      link.insert(link.end(), frame + 14, frame + incl);
    } else {
      link.assign(frame, frame + incl);
    }
    put32(out, sec, big_endian);
    put32(out, nanos ? usec * 1000 : usec, big_endian);
    put32(out, static_cast<uint32_t>(link.size()), big_endian);
    put32(out, static_cast<uint32_t>(link.size()), big_endian);
    out.insert(out.end(), link.begin(), link.end());
    off += 16 + incl;
  }
  return out;
}

/// Splits every IPv4 datagram of an Ethernet pcap into 1480-byte fragments, emitted in
/// reverse order for odd datagrams (reassembly must not rely on order). The lidar datagram
/// number drop_lidar (counting only the big ones) loses its middle fragment.
std::vector<uint8_t> fragment_pcap(const std::vector<uint8_t>& in, int drop_lidar) {
  std::vector<uint8_t> out(in.begin(), in.begin() + 24);
  int datagram = 0, lidar = 0;
  for (std::size_t off = 24; off + 16 <= in.size();) {
    const uint32_t incl = le32(&in[off + 8]);
    const uint8_t* frame = &in[off + 16];
    const std::size_t ihl = (frame[14] & 15) * 4;
    const std::size_t total = (frame[16] << 8) | frame[17];
    const std::size_t body = total - ihl;
    struct Piece { std::size_t at, len; bool more; };
    std::vector<Piece> pieces;
    for (std::size_t at = 0; at < body; at += 1480) pieces.push_back({at, std::min<std::size_t>(1480, body - at), at + 1480 < body});
    const bool big = pieces.size() > 1;
    if (datagram++ % 2) std::reverse(pieces.begin(), pieces.end());
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      if (big && lidar == drop_lidar && k == pieces.size() / 2) continue;
      const Piece& pc = pieces[k];
      std::vector<uint8_t> rec(frame, frame + 14 + ihl);
      const std::size_t len = ihl + pc.len;
      rec[16] = static_cast<uint8_t>(len >> 8), rec[17] = static_cast<uint8_t>(len);
      const std::size_t fo = (pc.at / 8) | (pc.more ? 0x2000 : 0);
      rec[20] = static_cast<uint8_t>(fo >> 8), rec[21] = static_cast<uint8_t>(fo);
      rec.insert(rec.end(), frame + 14 + ihl + pc.at, frame + 14 + ihl + pc.at + pc.len);
      for (int i = 0; i < 2; ++i) put32(out, le32(&in[off + 4 * i]), false);
      put32(out, static_cast<uint32_t>(rec.size()), false);
      put32(out, static_cast<uint32_t>(rec.size()), false);
      out.insert(out.end(), rec.begin(), rec.end());
    }
    if (big) ++lidar;
    off += 16 + incl;
  }
  return out;
}

std::vector<std::string> range_digests(const fs::path& pcap, const fs::path& meta) {
  auto sensor = std::make_shared<const lvo::SensorInfo>(lvo::ouster::parse_metadata_file(meta.string()));
  lvo::ouster::PcapScanSource src(pcap.string(), sensor, {});
  std::vector<std::string> out;
  while (auto f = src.next_raw()) {
    out.push_back(lvo::test::md5_hex(f->range_mm.data(), f->range_mm.size() * 4) +
                  lvo::test::md5_hex(f->timestamp_ns.data(), f->timestamp_ns.size() * 8));
  }
  return out;
}

std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const lvo::InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

}  // namespace

TEST(OusterPcap, EverySamplePcapGivesTheExpectedFrames) {
  LVO_REQUIRE_OUSTER_DATA(data);
  // Every pcap with a same-stem JSON must be in the table, so new sample files are not skipped.
  for (const auto& e : fs::directory_iterator(data / "pcaps")) {
    if (e.path().extension() != ".pcap") continue;
    if (fs::exists(fs::path(e.path()).replace_extension(".json"))) {
      EXPECT_TRUE(kPcaps.count(e.path().filename().string())) << e.path() << " has no expectation";
    }
  }
  for (const auto& [pcap, exp] : kPcaps) {
    SCOPED_TRACE(pcap);
    int width = 0, height = 0;
    EXPECT_EQ(count_frames(data / "pcaps" / pcap, data / "pcaps" / exp.metadata, &width, &height), exp.frames);
    if (exp.frames > 0) {
      EXPECT_EQ(width, exp.width);
      EXPECT_EQ(height, exp.height);
    }
  }
}

TEST(OusterPcap, SameStemMetadataIsFoundAutomatically) {
  LVO_REQUIRE_OUSTER_DATA(data);
  auto src = lvo::open_scan_source((data / "pcaps" / "OS-2-128-U1_v2.3.0_1024x10.pcap").string(), {});
  EXPECT_EQ(src->sensor()->prod_line, "OS-2-128");
  EXPECT_EQ(src->describe(), "pcap OS-2-128-U1_v2.3.0_1024x10.pcap (RNG19_RFL8_SIG16_NIR16, 1024x128)");
  ASSERT_TRUE(src->next());
  EXPECT_FALSE(src->next());
}

TEST(OusterPcap, RecordedFragmentsAreReassembled) {
  LVO_REQUIRE_OUSTER_DATA(data);
  // The big sample captures hold whole (offloaded) datagrams; these were captured at 1514-byte
  // MTU, so each lidar packet arrives as several IPv4 fragments.
  const auto pcaps = data / "pcaps";
  auto sensor = std::make_shared<const lvo::SensorInfo>(
      lvo::ouster::parse_metadata_file((pcaps / "duplicate_id.json").string()));
  lvo::ouster::PcapScanSource src((pcaps / "duplicate_id.pcap").string(), sensor, {});
  while (src.next_raw()) {
  }
  EXPECT_EQ(src.pcap_stats().fragments, 7u);
  EXPECT_EQ(src.pcap_stats().reassembled, 1u);
  EXPECT_EQ(src.batcher_stats().packets_accepted, 1u);

  auto sensor2 = std::make_shared<const lvo::SensorInfo>(
      lvo::ouster::parse_metadata_file((pcaps / "same_ports_legacy.2.json").string()));
  lvo::ouster::PcapScanSource src2((pcaps / "same_ports_legacy.pcap").string(), sensor2, {});
  while (src2.next_raw()) {
  }
  EXPECT_EQ(src2.pcap_stats().fragments, 26u);
  EXPECT_EQ(src2.pcap_stats().reassembled, 2u);  // one 64-beam and one 128-beam LEGACY packet
  EXPECT_EQ(src2.batcher_stats().packets_accepted, 1u);
}

TEST(OusterPcap, SyntheticFragmentsInAnyOrderGiveTheSameFrames) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto pcap = data / "pcaps" / "OS-1-128_v2.3.0_1024x10_lb_n3.pcap";
  const auto meta = data / "pcaps" / "OS-1-128_v2.3.0_1024x10.json";
  const auto reference = range_digests(pcap, meta);
  lvo::test::TempDir tmp("lvo_pcap_frag");
  write_bytes(tmp.path() / "frag.pcap", fragment_pcap(read_bytes(pcap), -1));
  auto sensor = std::make_shared<const lvo::SensorInfo>(lvo::ouster::parse_metadata_file(meta.string()));
  {
    lvo::ouster::PcapScanSource src((tmp.path() / "frag.pcap").string(), sensor, {});
    std::vector<std::string> got;
    while (auto f = src.next_raw())
      got.push_back(lvo::test::md5_hex(f->range_mm.data(), f->range_mm.size() * 4) +
                    lvo::test::md5_hex(f->timestamp_ns.data(), f->timestamp_ns.size() * 8));
    EXPECT_EQ(got, reference);
    EXPECT_EQ(src.pcap_stats().reassembled, 192u);  // the 30 IMU packets fit one fragment
  }
  // Lose one fragment of lidar packet 70 (frame 2): that packet never completes, its 16
  // columns are missing (1.6% < 10%), so the frame is kept with them invalid.
  write_bytes(tmp.path() / "lossy.pcap", fragment_pcap(read_bytes(pcap), 70));
  lvo::ouster::PcapScanSource lossy((tmp.path() / "lossy.pcap").string(), sensor, {});
  int frames = 0, invalid_columns = 0;
  while (auto scan = lossy.next()) {
    ++frames;
    for (auto v : scan->column_valid) invalid_columns += v ? 0 : 1;
  }
  EXPECT_EQ(frames, 3);
  EXPECT_EQ(invalid_columns, 16);
  EXPECT_EQ(lossy.batcher_stats().packets_accepted, 191u);
}

TEST(OusterPcap, ByteOrderNanosecondAndLinuxCookedVariantsDecodeIdentically) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto pcap = data / "pcaps" / "OS-1-128_v2.3.0_1024x10_lb_n3.pcap";
  const auto meta = data / "pcaps" / "OS-1-128_v2.3.0_1024x10.json";
  const auto reference = range_digests(pcap, meta);
  ASSERT_EQ(reference.size(), 3u);
  lvo::test::TempDir tmp("lvo_pcap_variants");
  const auto original = read_bytes(pcap);
  for (int variant = 0; variant < 8; ++variant) {
    const bool be = variant & 1, ns = variant & 2, sll = variant & 4;
    SCOPED_TRACE(::testing::Message() << "big_endian=" << be << " ns=" << ns << " sll=" << sll);
    const auto path = tmp.path() / ::testing::PrintToString(variant).append(".pcap");
    write_bytes(path, rewrite_pcap(original, be, ns, sll));
    EXPECT_EQ(range_digests(path, meta), reference);
  }
}

TEST(OusterPcap, TruncatedCopyYieldsTheFramesBeforeTheCut) {
  LVO_REQUIRE_OUSTER_DATA(data);
  lvo::test::TempDir tmp("lvo_pcap_trunc");
  auto bytes = read_bytes(data / "pcaps" / "OS-1-128_v2.3.0_1024x10_lb_n3.pcap");
  const auto meta = data / "pcaps" / "OS-1-128_v2.3.0_1024x10.json";
  bytes.resize(bytes.size() * 6 / 10 + 7);  // mid-record, inside the second frame
  write_bytes(tmp.path() / "cut.pcap", bytes);
  EXPECT_EQ(count_frames(tmp.path() / "cut.pcap", meta), 1);
  bytes.resize(30);  // global header + part of a record header
  write_bytes(tmp.path() / "cut.pcap", bytes);
  EXPECT_EQ(count_frames(tmp.path() / "cut.pcap", meta), 0);
  bytes.resize(10);
  write_bytes(tmp.path() / "cut.pcap", bytes);
  EXPECT_NE(input_error([&] { count_frames(tmp.path() / "cut.pcap", meta); }).find("truncated"), std::string::npos);
}

TEST(OusterPcap, GarbageAndUnknownFilesAreRejectedClearly) {
  LVO_REQUIRE_OUSTER_DATA(data);
  lvo::test::TempDir tmp("lvo_pcap_garbage");
  const auto meta = data / "pcaps" / "OS-1-128_v2.3.0_1024x10.json";
  std::mt19937 rng(42);
  std::vector<uint8_t> junk(100000);
  for (auto& b : junk) b = static_cast<uint8_t>(rng());
  write_bytes(tmp.path() / "junk.bin", junk);
  const auto msg = input_error([&] { count_frames(tmp.path() / "junk.bin", meta); });
  EXPECT_NE(msg.find("junk.bin"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown input format"), std::string::npos) << msg;
  EXPECT_NE(msg.find("pcap"), std::string::npos) << "should list the supported formats: " << msg;

  // Valid pcap header followed by garbage records: either a clear error or no frames, no crash.
  auto header = read_bytes(data / "pcaps" / "empty_pcap.pcap");
  header.insert(header.end(), junk.begin(), junk.end());
  write_bytes(tmp.path() / "junk.pcap", header);
  const auto msg2 = input_error([&] { EXPECT_EQ(count_frames(tmp.path() / "junk.pcap", meta), 0); });
  EXPECT_TRUE(msg2 == "<no InputError>" || msg2.find("junk.pcap") != std::string::npos) << msg2;

  // Random bytes after the header, but each record made plausible-sized so parsing goes deep.
  std::vector<uint8_t> deep = read_bytes(data / "pcaps" / "empty_pcap.pcap");
  for (int r = 0; r < 2000; ++r) {
    const uint32_t len = rng() % 1600;
    for (uint32_t v : {0u, 0u, len, len}) put32(deep, v, false);
    for (uint32_t i = 0; i < len; ++i) deep.push_back(static_cast<uint8_t>(rng()));
    if (len > 34) deep[deep.size() - len + 12] = 0x08, deep[deep.size() - len + 13] = 0x00,
                  deep[deep.size() - len + 14] = 0x45;  // looks like Ethernet + IPv4
  }
  write_bytes(tmp.path() / "deep.pcap", deep);
  EXPECT_EQ(count_frames(tmp.path() / "deep.pcap", meta), 0);

  write_bytes(tmp.path() / "ng.pcapng", {0x0A, 0x0D, 0x0D, 0x0A, 0, 0, 0, 0});
  EXPECT_NE(input_error([&] { count_frames(tmp.path() / "ng.pcapng", meta); }).find("pcapng"), std::string::npos);
  EXPECT_NE(input_error([&] { count_frames(tmp.path() / "missing.pcap", meta); }).find("no such file"),
            std::string::npos);
}

TEST(OusterPcap, EmptyForeignAndImuOnlyCaptures) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto pcaps = data / "pcaps";
  EXPECT_EQ(count_frames(pcaps / "empty_pcap.pcap", pcaps / "empty_pcap.json"), 0);
  // A Velodyne packet is not an Ouster one: no frames, whatever metadata is given.
  EXPECT_EQ(count_frames(pcaps / "VLI-16-one-packet.pcap", pcaps / "OS-1-128_v2.3.0_1024x10.json"), 0);
  // Without -m the same-stem JSON is looked for, and its absence explained.
  const auto msg = input_error([&] { lvo::open_scan_source((pcaps / "VLI-16-one-packet.pcap").string(), {}); });
  EXPECT_NE(msg.find("VLI-16-one-packet.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find("-m"), std::string::npos) << msg;
  // IMU-only capture: its metadata names a profile lidarvo cannot decode; with another one, 0 frames.
  const auto zm = input_error([&] { count_frames(pcaps / "imu_zm_no_lidar.pcap", pcaps / "imu_zm_no_lidar_0.json"); });
  EXPECT_NE(zm.find("RNG19_RFL8_SIG16_NIR16_ZONE16"), std::string::npos) << zm;
  EXPECT_NE(zm.find("not supported"), std::string::npos) << zm;
  EXPECT_EQ(count_frames(pcaps / "imu_zm_no_lidar.pcap", pcaps / "OS-1-128_v2.3.0_1024x10.json"), 0);
}

TEST(OusterPcap, ForeignInitIdPacketsAreIgnored) {
  LVO_REQUIRE_OUSTER_DATA(data);
  // Two sensors on one port whose packets have the same size: only init_id separates them.
  const auto pcaps = data / "pcaps";
  for (const char* meta : {"same_ports_nonlegacy.1.json", "same_ports_nonlegacy.2.json"}) {
    SCOPED_TRACE(meta);
    auto sensor = std::make_shared<const lvo::SensorInfo>(lvo::ouster::parse_metadata_file((pcaps / meta).string()));
    lvo::ouster::PcapScanSource src((pcaps / "same_ports_nonlegacy.pcap").string(), sensor, {});
    while (src.next()) {
    }
    EXPECT_EQ(src.batcher_stats().packets_accepted, 1u);
    EXPECT_EQ(src.batcher_stats().packets_wrong_init_id, 1u);
  }
}
