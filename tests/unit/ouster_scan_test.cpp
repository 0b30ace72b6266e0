// Scan assembly: packet layouts, batcher policies on synthetic packets (written with the same
// PacketFormat table), destagger and timestamps on real frames, valid-return fractions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "lvo/errors.hpp"
#include "lvo/ouster/destagger.hpp"
#include "lvo/ouster/metadata_json.hpp"
#include "lvo/ouster/packet_format.hpp"
#include "lvo/ouster/pcap_scan_source.hpp"
#include "lvo/ouster/scan_batcher.hpp"
#include "lvo/ouster/scan_builder.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;
using namespace lvo::ouster;
using lvo::UdpProfile;

TEST(OusterPacketFormat, SizesMatchTheDocumentedTable) {
  const struct {
    UdpProfile p;
    std::size_t h64, h128;
  } rows[] = {{UdpProfile::Legacy, 12608, 24896},
              {UdpProfile::Rng19Rfl8Sig16Nir16, 12544, 24832},
              {UdpProfile::Rng19Rfl8Sig16Nir16Dual, 16640, 33024},
              {UdpProfile::Rng15Rfl8Nir8, 4352, 8448},
              {UdpProfile::Rng15Rfl8Nir8Dual, 8448, 16640}};
  for (const auto& r : rows) {
    EXPECT_EQ(make_packet_format(r.p, 64, 16).packet_bytes(), r.h64) << to_string(r.p);
    EXPECT_EQ(make_packet_format(r.p, 128, 16).packet_bytes(), r.h128) << to_string(r.p);
  }
  EXPECT_EQ(make_packet_format(UdpProfile::Legacy, 32, 16).packet_bytes(), 6464u);
  EXPECT_THROW(make_packet_format(UdpProfile::Rng19Rfl8Sig16Nir16Dual, 256, 16), lvo::InputError);  // > 64 KiB
}

TEST(OusterPacketFormat, BitFieldsRoundTrip) {
  uint8_t buf[16] = {};
  const BitField f{19, 5, 1}, g{0, 19, 1}, scaled{24, 8, 16};
  g.write(buf, 0x7FFFF);
  f.write(buf, 0x15);
  scaled.write(buf, 16 * 0xAB);
  EXPECT_EQ(g.read(buf), 0x7FFFFu);
  EXPECT_EQ(f.read(buf), 0x15u);
  EXPECT_EQ(scaled.read(buf), 16u * 0xAB);
  EXPECT_EQ(buf[3], 0xAB);
}

namespace {

std::shared_ptr<lvo::SensorInfo> small_sensor(UdpProfile profile) {
  auto s = std::make_shared<lvo::SensorInfo>();
  s->pixels_per_column = 8;
  s->columns_per_frame = 512;
  s->columns_per_packet = 16;
  s->frame_rate_hz = 10;
  s->column_window = {0, 511};
  s->pixel_shift_by_row = {3, 1, -1, -3, 3, 1, -1, -3};
  s->beam_altitude_angles_deg = {10, 7, 4, 1, -1, -4, -7, -10};
  s->beam_azimuth_angles_deg = {1, -1, 1, -1, 1, -1, 1, -1};
  s->udp_profile = profile;
  s->initialization_id = 4242;
  s->lidar_to_sensor_transform = {-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 36.18, 0, 0, 0, 1};
  s->beam_to_lidar_transform = {1, 0, 0, 15.8, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  return s;
}

constexpr uint64_t kT0 = 1'000'000'000;
constexpr int64_t kColumnNs = 195'312;  // 1 / (10 Hz * 512) rounded

/// A packet of columns first_m .. first_m + 15 of `frame`; pixel values derived from (row, m).
std::vector<uint8_t> make_packet(const lvo::SensorInfo& s, uint32_t frame, int first_m, uint32_t init_id) {
  const PacketFormat f = make_packet_format(s);
  std::vector<uint8_t> p(f.packet_bytes(), 0);
  f.packet_frame_id.write(p.data(), frame);
  f.init_id.write(p.data(), init_id);
  for (int c = 0; c < f.columns_per_packet; ++c) {
    uint8_t* col = p.data() + f.column_offset(c);
    const int m = first_m + c;
    f.timestamp_ns.write(col, kT0 + static_cast<uint64_t>(m) * kColumnNs);
    f.measurement_id.write(col, static_cast<uint64_t>(m));
    f.column_frame_id.write(col, frame);
    f.encoder_count.write(col, static_cast<uint64_t>(m) * 176);
    f.column_status.write(col, f.header_kind == PacketHeaderKind::None ? 0xFFFFFFFFu : 1u);
    for (int row = 0; row < s.pixels_per_column; ++row) {
      uint8_t* px = p.data() + f.pixel_offset(c, row);
      f.range_mm.write(px, 8u * static_cast<uint64_t>(1000 + 10 * row + m));
      f.reflectivity.write(px, static_cast<uint64_t>((row + m) % 256));
      f.signal.write(px, static_cast<uint64_t>(row * 100 + m));
      f.near_ir.write(px, 16u * static_cast<uint64_t>((row * 7 + m) % 256));
    }
  }
  return p;
}

/// Frames from feeding packets of `frames` rotations, skipping the packets listed in `skip`.
std::vector<RawFrame> run(const std::shared_ptr<lvo::SensorInfo>& s, int frames, const std::vector<int>& skip,
                          ScanBatcher** keep = nullptr) {
  static std::unique_ptr<ScanBatcher> batcher;
  batcher = std::make_unique<ScanBatcher>(s, 0.1, "synthetic");
  std::vector<RawFrame> out;
  int index = 0;
  for (int fr = 0; fr < frames; ++fr)
    for (int m = 0; m < s->columns_per_frame; m += 16, ++index)
      if (std::find(skip.begin(), skip.end(), index) == skip.end())
        batcher->add_packet(make_packet(*s, 100 + fr, m, s->initialization_id), out);
  if (auto last = batcher->flush()) out.push_back(std::move(*last));
  if (keep) *keep = batcher.get();
  return out;
}

}  // namespace

TEST(OusterScanBatcher, EveryProfileDecodesWhatTheTableWrites) {
  for (auto profile : {UdpProfile::Legacy, UdpProfile::Rng19Rfl8Sig16Nir16, UdpProfile::Rng19Rfl8Sig16Nir16Dual,
                       UdpProfile::Rng15Rfl8Nir8, UdpProfile::Rng15Rfl8Nir8Dual}) {
    SCOPED_TRACE(to_string(profile));
    const auto s = small_sensor(profile);
    const auto frames = run(s, 2, {});
    ASSERT_EQ(frames.size(), 2u);
    const RawFrame& f = frames[1];
    EXPECT_EQ(f.frame_id, 101u);
    EXPECT_EQ(f.signal.empty(), !lvo::profile_has_signal(profile));
    for (int row : {0, 7})
      for (int m : {0, 5, 511}) {
        const std::size_t k = static_cast<std::size_t>(row) * 512 + m;
        EXPECT_EQ(f.range_mm[k], 8u * static_cast<uint32_t>(1000 + 10 * row + m));
        EXPECT_EQ(f.reflectivity[k], (row + m) % 256);
        EXPECT_EQ(f.near_ir[k], 16 * ((row * 7 + m) % 256));
        if (!f.signal.empty()) {
          EXPECT_EQ(f.signal[k], row * 100 + m);
        }
        EXPECT_EQ(f.timestamp_ns[m], kT0 + static_cast<uint64_t>(m) * kColumnNs);
        EXPECT_EQ(f.measurement_id[m], m);
        EXPECT_EQ(f.encoder_count[m], profile == UdpProfile::Legacy ? m * 176u : 0u);
      }
  }
}

TEST(OusterScanBatcher, IncompleteFramesAreKeptOrDroppedByMissingFraction) {
  const auto s = small_sensor(UdpProfile::Rng19Rfl8Sig16Nir16);
  // 32 packets per frame. Frame 0: lose packets 0 and 5 (32 of 512 columns = 6.25%): kept.
  // Frame 1: lose 4 packets (12.5%): dropped. Frame 2 complete.
  ScanBatcher* b = nullptr;
  const auto frames = run(s, 3, {0, 5, 40, 41, 42, 43}, &b);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].frame_id, 100u);
  EXPECT_EQ(frames[1].frame_id, 102u);
  EXPECT_EQ(b->stats().frames_dropped, 1u);
  EXPECT_EQ(b->window_columns_ok(frames[0]), 512 - 32);

  // The kept frame: missing columns invalid, their pixels invalid, their timestamps extrapolated.
  const auto lut = make_xyz_lut(*s);
  const auto scan = make_lidar_scan(frames[0], s, lut, 0);
  for (int m = 0; m < 512; ++m) {
    const bool lost = m < 16 || (m >= 80 && m < 96);
    EXPECT_EQ(scan.column_valid[m], lost ? 0 : 1) << m;
    EXPECT_NEAR(static_cast<double>(scan.column_timestamp_ns[m]), static_cast<double>(kT0 + m * kColumnNs), 20.0 * 512)
        << m;
  }
  // Column 0 missing: extrapolated back from column 16 with the nominal 195312.5 ns spacing.
  EXPECT_NEAR(static_cast<double>(scan.timestamp_ns()), static_cast<double>(kT0), 100.0);
  for (int u = 0; u < 8; ++u)
    for (int v = 0; v < 512; ++v) {
      const int m = (v - s->pixel_shift_by_row[u] + 512) % 512;
      EXPECT_EQ(scan.valid[u * 512 + v], scan.column_valid[m]) << u << "," << v;
    }
}

TEST(OusterScanBatcher, ForeignWrongSizeAndOutOfRangePacketsAreIgnored) {
  const auto s = small_sensor(UdpProfile::Rng15Rfl8Nir8);
  ScanBatcher batcher(s, 0.1, "synthetic");
  std::vector<RawFrame> out;
  EXPECT_FALSE(batcher.add_packet(make_packet(*s, 7, 0, 999), out));  // other sensor session
  auto short_packet = make_packet(*s, 7, 0, s->initialization_id);
  short_packet.pop_back();
  EXPECT_FALSE(batcher.add_packet(short_packet, out));
  EXPECT_TRUE(batcher.add_packet(make_packet(*s, 7, 600, s->initialization_id), out));  // ids >= W
  EXPECT_FALSE(batcher.add_packet({}, out));
  EXPECT_EQ(batcher.stats().packets_wrong_init_id, 1u);
  EXPECT_EQ(batcher.stats().columns_out_of_range, 16u);
  EXPECT_FALSE(batcher.flush());
}

TEST(OusterDestagger, InverseRestoresAndShiftMovesColumns) {
  const std::vector<int> shifts = {2, -1, 0};
  std::vector<int> img(3 * 5), out(15), back(15);
  for (int i = 0; i < 15; ++i) img[i] = i;
  destagger<int>(img, out, 3, 5, shifts);
  destagger<int>(out, back, 3, 5, shifts, 1, true);
  EXPECT_EQ(back, img);
  EXPECT_EQ(out[0 * 5 + 2], img[0]);      // D[u][(v + shift) mod W] = S[u][v]
  EXPECT_EQ(out[1 * 5 + 4], img[5 + 0]);  // shift -1 wraps
  EXPECT_EQ(out[2 * 5 + 3], img[10 + 3]);
}

namespace {
struct RealFrames {
  std::shared_ptr<const lvo::SensorInfo> sensor;
  std::vector<RawFrame> raw;
  std::vector<lvo::LidarScan> scans;
};

RealFrames decode(const fs::path& pcap, const fs::path& meta) {
  RealFrames r;
  r.sensor = std::make_shared<const lvo::SensorInfo>(parse_metadata_file(meta.string()));
  PcapScanSource src(pcap.string(), r.sensor, {});
  const auto lut = make_xyz_lut(*r.sensor);
  while (auto f = src.next_raw()) {
    r.scans.push_back(make_lidar_scan(*f, r.sensor, lut, r.raw.size()));
    r.raw.push_back(std::move(*f));
  }
  return r;
}

double valid_fraction(const lvo::LidarScan& s) {
  return static_cast<double>(std::count(s.valid.begin(), s.valid.end(), 1)) / static_cast<double>(s.valid.size());
}
}  // namespace

TEST(OusterRealScan, DestaggerAndPixelTimestampsAreConsistent) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto r = decode(data / "pcaps" / "OS-1-128_v2.3.0_1024x10_lb_n3.pcap", data / "pcaps" / "OS-1-128_v2.3.0_1024x10.json");
  ASSERT_EQ(r.scans.size(), 3u);
  const auto& scan = r.scans[1];
  const auto& raw = r.raw[1];
  const int H = scan.height, W = scan.width;
  double staggered_step = 0, destaggered_step = 0;
  for (int u = 0; u < H; ++u) {
    for (int v = 0; v < W; ++v) {
      const int m = (v - r.sensor->pixel_shift_by_row[u] + W) % W;
      const std::size_t d = static_cast<std::size_t>(u) * W + v, s = static_cast<std::size_t>(u) * W + m;
      ASSERT_FLOAT_EQ(scan.range_m[d], static_cast<float>(raw.range_mm[s] * 0.001));
      ASSERT_EQ(scan.near_ir[d], raw.near_ir[s]);
      ASSERT_EQ(scan.pixel_timestamp_ns(u, v), static_cast<int64_t>(raw.timestamp_ns[m]));
      if (u + 1 < H) {
        staggered_step += std::abs(static_cast<double>(raw.range_mm[s + W]) - raw.range_mm[s]);
        destaggered_step += std::abs(scan.range_m[d + W] - scan.range_m[d]) * 1000.0;
      }
    }
  }
  // Destaggering lines beams up in azimuth: neighbouring rows become far more alike.
  EXPECT_LT(destaggered_step, 0.6 * staggered_step);
  EXPECT_TRUE(scan.signal.empty());  // RNG15 profile has no signal channel
  // Column timestamps step by ~1 / (10 Hz * 1024) = 97.7 us; frames 100 ms apart.
  for (int m = 1; m < W; ++m) {
    const int64_t dt = scan.column_timestamp_ns[m] - scan.column_timestamp_ns[m - 1];
    ASSERT_GT(dt, 90'000) << m;
    ASSERT_LT(dt, 105'000) << m;
  }
  EXPECT_NEAR(static_cast<double>(r.scans[2].timestamp_ns() - r.scans[1].timestamp_ns()), 1e8, 1e6);
  EXPECT_EQ(scan.frame_id, 1796u);
  EXPECT_EQ(scan.scan_index, 1u);
}

TEST(OusterRealScan, ValidReturnFractionsArePlausible) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto pcaps = data / "pcaps";
  const auto lb = decode(pcaps / "OS-1-128_v2.3.0_1024x10_lb_n3.pcap", pcaps / "OS-1-128_v2.3.0_1024x10.json");
  for (const auto& s : lb.scans) {
    std::printf("lb_n3 frame %u: valid %.4f\n", s.frame_id, valid_fraction(s));
    EXPECT_GT(valid_fraction(s), 0.81);  // measured 0.8191 .. 0.8213
    EXPECT_LT(valid_fraction(s), 0.83);
  }
  for (const char* stem : {"OS-0-128-U1_v2.3.0_1024x10", "OS-0-32-U1_v2.2.0_1024x10", "OS-1-32-G_v2.1.1_1024x10",
                           "OS-2-128-U1_v2.3.0_1024x10", "OS-2-32-U0_v2.0.0_1024x10", "crc_test"}) {
    const auto r = decode(pcaps / (std::string(stem) + ".pcap"), pcaps / (std::string(stem) + ".json"));
    ASSERT_EQ(r.scans.size(), 1u) << stem;
    std::printf("%s: valid %.4f\n", stem, valid_fraction(r.scans[0]));
    EXPECT_GT(valid_fraction(r.scans[0]), 0.3) << stem;
    EXPECT_LE(valid_fraction(r.scans[0]), 1.0) << stem;
  }
}

TEST(OusterRealScan, WindowedFramesMarkOnlyWindowColumnsValid) {
  LVO_REQUIRE_OUSTER_DATA(data);
  for (const char* stem : {"windowed_frame1", "windowed_frame2"}) {
    SCOPED_TRACE(stem);
    const auto r = decode(data / "pcaps" / (std::string(stem) + ".pcap"),
                          data / "pcaps" / (std::string(stem) + "_0.json"));
    ASSERT_EQ(r.scans.size(), 1u);
    const auto& scan = r.scans[0];
    for (int m = 0; m < scan.width; ++m) {
      EXPECT_EQ(scan.column_valid[m], r.sensor->in_column_window(m) ? 1 : 0) << m;
      if (m > 0) {
        EXPECT_GT(scan.column_timestamp_ns[m], scan.column_timestamp_ns[m - 1]) << m;
      }
    }
  }
}
