#include "lvo/ouster/packet_format.hpp"

#include <string>

#include "lvo/errors.hpp"

namespace lvo::ouster {

uint64_t BitField::read(const uint8_t* base) const {
  if (!present()) return 0;
  // Every field in the table satisfies (offset % 8) + width <= 64, so one u64 holds it.
  const int first_byte = offset_bits / 8;
  const int shift = offset_bits % 8;
  const int nbytes = (shift + width_bits + 7) / 8;
  uint64_t acc = 0;
  for (int i = nbytes - 1; i >= 0; --i) acc = (acc << 8) | base[first_byte + i];
  acc >>= shift;
  const uint64_t mask = width_bits >= 64 ? ~uint64_t{0} : ((uint64_t{1} << width_bits) - 1);
  return (acc & mask) * multiplier;
}

void BitField::write(uint8_t* base, uint64_t value) const {
  if (!present()) return;
  const uint64_t raw = value / multiplier;
  for (int b = 0; b < width_bits; ++b) {
    const int bit = offset_bits + b;
    const uint8_t m = static_cast<uint8_t>(1u << (bit % 8));
    if ((raw >> b) & 1u)
      base[bit / 8] |= m;
    else
      base[bit / 8] &= static_cast<uint8_t>(~m);
  }
}

uint32_t PacketFormat::frame_id(std::span<const uint8_t> payload, int column) const {
  if (header_kind == PacketHeaderKind::None)
    return static_cast<uint32_t>(column_frame_id.read(payload.data() + column_offset(column)));
  return static_cast<uint32_t>(packet_frame_id.read(payload.data()));
}

namespace {

/// One row per profile: the sizes and pixel bit map of FORMATS.md 3.2 (first return only).
struct ProfileLayout {
  UdpProfile profile;
  PacketHeaderKind header;
  std::size_t packet_header, column_header, pixel, column_footer, packet_footer;
  BitField range_mm, reflectivity, signal, near_ir;
};

constexpr ProfileLayout kLayouts[] = {
    // LEGACY: range 20 bits; reflectivity read as 8 bits at byte 4 (current SDK, matches its digests).
    {UdpProfile::Legacy, PacketHeaderKind::None, 0, 16, 12, 4, 0,
     {0, 20, 1}, {32, 8, 1}, {48, 16, 1}, {64, 16, 1}},
    {UdpProfile::Rng19Rfl8Sig16Nir16, PacketHeaderKind::Standard, 32, 12, 12, 0, 32,
     {0, 19, 1}, {32, 8, 1}, {48, 16, 1}, {64, 16, 1}},
    {UdpProfile::Rng19Rfl8Sig16Nir16Dual, PacketHeaderKind::Standard, 32, 12, 16, 0, 32,
     {0, 19, 1}, {24, 8, 1}, {64, 16, 1}, {96, 16, 1}},
    // Low-data profiles: range in 8 mm units, near-IR in 1/16 units (SDK rescales both).
    {UdpProfile::Rng15Rfl8Nir8, PacketHeaderKind::Standard, 32, 12, 4, 0, 32,
     {0, 15, 8}, {16, 8, 1}, {}, {24, 8, 16}},
    {UdpProfile::Rng15Rfl8Nir8Dual, PacketHeaderKind::Fusa, 32, 12, 8, 0, 32,
     {0, 15, 8}, {16, 8, 1}, {}, {24, 8, 16}},
};

}  // namespace

PacketFormat make_packet_format(UdpProfile profile, int pixels_per_column, int columns_per_packet) {
  const ProfileLayout* layout = nullptr;
  for (const auto& l : kLayouts)
    if (l.profile == profile) layout = &l;
  if (!layout) throw InputError(std::string("no packet layout for profile ") + to_string(profile));
  if (pixels_per_column < 1 || columns_per_packet < 1)
    throw InputError("packet layout needs pixels_per_column >= 1 and columns_per_packet >= 1");

  PacketFormat f;
  f.profile = profile;
  f.header_kind = layout->header;
  f.pixels_per_column = pixels_per_column;
  f.columns_per_packet = columns_per_packet;
  f.packet_header_bytes = layout->packet_header;
  f.column_header_bytes = layout->column_header;
  f.pixel_bytes = layout->pixel;
  f.column_footer_bytes = layout->column_footer;
  f.packet_footer_bytes = layout->packet_footer;
  f.range_mm = layout->range_mm;
  f.reflectivity = layout->reflectivity;
  f.signal = layout->signal;
  f.near_ir = layout->near_ir;

  f.timestamp_ns = {0, 64, 1};
  f.measurement_id = {64, 16, 1};
  switch (layout->header) {
    case PacketHeaderKind::None: {
      f.column_frame_id = {80, 16, 1};
      f.encoder_count = {96, 32, 1};
      // Block status is the column footer word, after the pixels.
      const int footer_bits = static_cast<int>((f.column_header_bytes + pixels_per_column * f.pixel_bytes) * 8);
      f.column_status = {footer_bits, 32, 1};
      break;
    }
    case PacketHeaderKind::Standard:
      f.packet_type = {0, 16, 1};
      f.packet_frame_id = {16, 16, 1};
      f.init_id = {32, 24, 1};
      f.prod_sn = {56, 40, 1};
      f.column_status = {80, 16, 1};
      break;
    case PacketHeaderKind::Fusa:
      f.packet_type = {0, 8, 1};
      f.init_id = {8, 24, 1};
      f.packet_frame_id = {32, 32, 1};
      f.prod_sn = {88, 40, 1};
      f.column_status = {80, 16, 1};
      break;
  }
  if (f.packet_bytes() > 65535)
    throw InputError(std::string("profile ") + to_string(profile) + " with " + std::to_string(pixels_per_column) +
                     " beams x " + std::to_string(columns_per_packet) + " columns gives " +
                     std::to_string(f.packet_bytes()) + "-byte packets; a UDP payload is at most 65535 bytes");
  return f;
}

PacketFormat make_packet_format(const SensorInfo& sensor) {
  return make_packet_format(sensor.udp_profile, sensor.pixels_per_column, sensor.columns_per_packet);
}

}  // namespace lvo::ouster
