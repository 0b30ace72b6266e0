// packet_encoder: every profile's payloads decode back (through the reader's own batcher) to
// exactly the frame that was encoded; rounding, clamping and shape errors.
#include <memory>
#include <tuple>

#include <gtest/gtest.h>

#include "lvo/errors.hpp"
#include "lvo/ouster/packet_encoder.hpp"
#include "lvo/ouster/scan_batcher.hpp"
#include "lvo/sim/random.hpp"

namespace {

using namespace lvo;
using namespace lvo::ouster;

SensorInfo sensor_for(UdpProfile profile, int H, int W, int cpp) {
  SensorInfo s;
  s.pixels_per_column = H;
  s.columns_per_frame = W;
  s.columns_per_packet = cpp;
  s.column_window = {0, W - 1};
  s.pixel_shift_by_row.assign(static_cast<std::size_t>(H), 0);
  s.udp_profile = profile;
  s.initialization_id = 0xABCDE;
  s.frame_rate_hz = 10;
  return s;
}

/// A frame with random values in every field, a few invalid columns, a wrapping frame id.
RawFrame random_frame(const PacketFormat& f, int W, uint64_t seed) {
  RawFrame frame;
  frame.reset(f.pixels_per_column, W, f.profile, 70001);
  lvo::sim::KeyedRng rng(seed);
  for (int m = 0; m < W; ++m) {
    frame.timestamp_ns[m] = 1'000'000'000'000ull + static_cast<uint64_t>(m) * 97656u + (rng.next_u64() & 0xFF);
    frame.measurement_id[m] = static_cast<uint16_t>(m);
    frame.received[m] = 1;
    frame.status[m] = m % 37 == 5 ? 0 : valid_column_status(f);
    if (f.encoder_count.present()) frame.encoder_count[m] = static_cast<uint64_t>(m) * 88u;
  }
  for (std::size_t i = 0; i < frame.range_mm.size(); ++i) {
    frame.range_mm[i] = static_cast<uint32_t>(rng.next_u64() % 600'000);  // beyond RNG19's 524287: clamped
    if (!frame.signal.empty()) frame.signal[i] = static_cast<uint16_t>(rng.next_u64());
    if (!frame.reflectivity.empty()) frame.reflectivity[i] = static_cast<uint8_t>(rng.next_u64());
    if (!frame.near_ir.empty()) frame.near_ir[i] = static_cast<uint16_t>(rng.next_u64());
  }
  return frame;
}

uint32_t frame_id_as_sent(const PacketFormat& f, uint32_t id) {
  const BitField& field = f.header_kind == PacketHeaderKind::None ? f.column_frame_id : f.packet_frame_id;
  return field.width_bits >= 32 ? id : id & ((1u << field.width_bits) - 1);
}

class EncoderRoundTrip : public ::testing::TestWithParam<std::tuple<UdpProfile, int>> {};

TEST_P(EncoderRoundTrip, DecodesToExactlyTheEncodedFrame) {
  const auto [profile, H] = GetParam();
  const int W = 512, cpp = 16;
  const auto sensor = std::make_shared<const SensorInfo>(sensor_for(profile, H, W, cpp));
  const PacketFormat format = make_packet_format(*sensor);
  RawFrame frame = random_frame(format, W, 42 + H);
  quantize_to_format(frame, format);
  frame.frame_id = frame_id_as_sent(format, frame.frame_id);

  const PacketIdentity identity{sensor->initialization_id, 992146000760ull, 1};
  const auto payloads = encode_frame(frame, format, identity);
  ASSERT_EQ(payloads.size(), static_cast<std::size_t>(W / cpp));
  ScanBatcher batcher(sensor, 0.5);
  std::vector<RawFrame> done;
  for (const auto& p : payloads) {
    ASSERT_EQ(p.size(), format.packet_bytes());
    ASSERT_TRUE(batcher.add_packet(p, done));
    if (format.header_kind != PacketHeaderKind::None) {
      EXPECT_EQ(batcher.decoder().init_id(p), identity.init_id);
      EXPECT_EQ(format.prod_sn.read(p.data()), identity.prod_sn);
    }
  }
  auto decoded = batcher.flush();
  ASSERT_TRUE(decoded.has_value());
  EXPECT_EQ(decoded->frame_id, frame.frame_id);
  EXPECT_EQ(decoded->range_mm, frame.range_mm);
  EXPECT_EQ(decoded->signal, frame.signal);
  EXPECT_EQ(decoded->reflectivity, frame.reflectivity);
  EXPECT_EQ(decoded->near_ir, frame.near_ir);
  EXPECT_EQ(decoded->timestamp_ns, frame.timestamp_ns);
  EXPECT_EQ(decoded->measurement_id, frame.measurement_id);
  EXPECT_EQ(decoded->status, frame.status);
  EXPECT_EQ(decoded->encoder_count, frame.encoder_count);
}

INSTANTIATE_TEST_SUITE_P(Profiles, EncoderRoundTrip,
                         ::testing::Combine(::testing::Values(UdpProfile::Legacy, UdpProfile::Rng19Rfl8Sig16Nir16,
                                                              UdpProfile::Rng19Rfl8Sig16Nir16Dual,
                                                              UdpProfile::Rng15Rfl8Nir8, UdpProfile::Rng15Rfl8Nir8Dual),
                                            ::testing::Values(16, 64, 128)),
                         [](const auto& info) {
                           std::string name = to_string(std::get<0>(info.param));
                           for (char& c : name)
                             if (c == '_') c = 'x';
                           return name + "_H" + std::to_string(std::get<1>(info.param));
                         });

TEST(PacketEncoder, RepresentableValueRoundsToTheFieldsUnitAndClamps) {
  const BitField range15{0, 15, 8}, nir8{24, 8, 16}, range19{0, 19, 1}, absent{};
  EXPECT_EQ(representable_value(range15, 1003), 1000u);
  EXPECT_EQ(representable_value(range15, 1004), 1008u);  // halves round up
  EXPECT_EQ(representable_value(range15, 10'000'000), 32767u * 8u);
  EXPECT_EQ(representable_value(nir8, 23), 16u);
  EXPECT_EQ(representable_value(nir8, 24), 32u);
  EXPECT_EQ(representable_value(nir8, 65535), 255u * 16u);
  EXPECT_EQ(representable_value(range19, 524288), 524287u);
  EXPECT_EQ(representable_value(absent, 77), 0u);
}

TEST(PacketEncoder, QuantizeClearsMissingChannelsAndInvalidColumns) {
  const PacketFormat f = make_packet_format(UdpProfile::Rng15Rfl8Nir8, 16, 16);
  RawFrame frame;
  frame.reset(16, 32, UdpProfile::Rng19Rfl8Sig16Nir16, 0);  // has a signal channel RNG15 cannot carry
  std::fill(frame.range_mm.begin(), frame.range_mm.end(), 1005u);
  std::fill(frame.status.begin(), frame.status.end(), 1u);
  frame.status[3] = 0;
  quantize_to_format(frame, f);
  EXPECT_TRUE(frame.signal.empty());
  EXPECT_EQ(frame.range_mm[0], 1008u);
  EXPECT_EQ(frame.range_mm[3], 0u);       // row 0, invalid column 3
  EXPECT_EQ(frame.range_mm[32 + 3], 0u);  // row 1
}

TEST(PacketEncoder, RejectsFramesThatDoNotFitTheFormat) {
  const PacketFormat f = make_packet_format(UdpProfile::Rng19Rfl8Sig16Nir16, 64, 16);
  RawFrame frame;
  frame.reset(64, 520, f.profile, 0);  // 520 is not a multiple of 16
  EXPECT_THROW(encode_frame(frame, f, {}), InputError);
  frame.reset(32, 512, f.profile, 0);  // wrong number of beams
  EXPECT_THROW(encode_frame(frame, f, {}), InputError);
  frame.reset(64, 512, f.profile, 0);
  frame.range_mm.pop_back();
  EXPECT_THROW(encode_frame(frame, f, {}), InputError);
}

TEST(PacketEncoder, InvalidColumnsCarryZeroPixels) {
  const PacketFormat f = make_packet_format(UdpProfile::Rng19Rfl8Sig16Nir16, 16, 16);
  RawFrame frame = random_frame(f, 16, 3);
  frame.status[4] = 0;
  const auto payloads = encode_frame(frame, f, {});
  ASSERT_EQ(payloads.size(), 1u);
  for (int row = 0; row < 16; ++row) {
    const uint8_t* px = payloads[0].data() + f.pixel_offset(4, row);
    EXPECT_EQ(f.range_mm.read(px), 0u);
    EXPECT_EQ(f.signal.read(px), 0u);
  }
}

}  // namespace
