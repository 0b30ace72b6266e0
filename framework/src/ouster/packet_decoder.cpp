#include "lvo/ouster/packet_decoder.hpp"

#include <algorithm>
#include <bit>
#include <cstring>

namespace lvo::ouster {

namespace {

// A BitField read with one unaligned 64-bit load instead of a byte loop: valid when the field
// fits in the 8 bytes from its first byte (true of every pixel field in the table) and those 8
// bytes lie inside the payload (checked per column by the caller); little-endian hosts only.
struct FastField {
  std::size_t first_byte = 0;
  int shift = 0;
  uint64_t mask = 0;
  uint32_t multiplier = 1;
  bool present = false;

  explicit FastField(const BitField& f)
      : first_byte(static_cast<std::size_t>(f.offset_bits / 8)),
        shift(f.offset_bits % 8),
        mask(f.width_bits >= 64 ? ~uint64_t{0} : ((uint64_t{1} << f.width_bits) - 1)),
        multiplier(f.multiplier),
        present(f.present()) {}
  bool fits_in_word(const BitField& f) const { return !present || shift + f.width_bits <= 64; }
  uint64_t read(const uint8_t* base) const {
    uint64_t word;
    std::memcpy(&word, base + first_byte, sizeof word);
    return ((word >> shift) & mask) * multiplier;
  }
};

}  // namespace

PacketDecoder::PacketDecoder(PacketFormat format, uint32_t expected_init_id, int columns_per_frame)
    : format_(format), expected_init_id_(expected_init_id), columns_per_frame_(columns_per_frame) {}

PacketDecoder::PacketDecoder(const SensorInfo& sensor)
    : PacketDecoder(make_packet_format(sensor), sensor.initialization_id, sensor.columns_per_frame) {}

PacketCheck PacketDecoder::check(std::span<const uint8_t> payload) const {
  if (payload.size() != format_.packet_bytes()) return PacketCheck::WrongSize;
  if (format_.header_kind != PacketHeaderKind::None && expected_init_id_ != 0 &&
      init_id(payload) != expected_init_id_)
    return PacketCheck::WrongInitId;
  return PacketCheck::Ok;
}

uint32_t PacketDecoder::init_id(std::span<const uint8_t> payload) const {
  if (!format_.init_id.present() || payload.size() < format_.init_id.end_byte()) return 0;
  return static_cast<uint32_t>(format_.init_id.read(payload.data()));
}

ColumnHeader PacketDecoder::column(std::span<const uint8_t> payload, int c) const {
  ColumnHeader h;
  if (c < 0 || c >= format_.columns_per_packet || payload.size() < format_.packet_bytes()) return h;
  const uint8_t* col = payload.data() + format_.column_offset(c);
  h.timestamp_ns = format_.timestamp_ns.read(col);
  h.measurement_id = static_cast<uint16_t>(format_.measurement_id.read(col));
  h.frame_id = format_.frame_id(payload, c);
  h.status = format_.column_status.read(col);
  h.encoder_count = format_.encoder_count.read(col);
  return h;
}

bool PacketDecoder::write_column(std::span<const uint8_t> payload, int c, const ColumnHeader& header,
                                 RawFrame& frame) const {
  const int m = header.measurement_id;
  if (m >= frame.width || m >= columns_per_frame_ || payload.size() < format_.packet_bytes()) return false;
  frame.timestamp_ns[m] = header.timestamp_ns;
  frame.measurement_id[m] = header.measurement_id;
  frame.status[m] = header.status;
  frame.encoder_count[m] = header.encoder_count;
  frame.received[m] = 1;
  if (!header.valid()) return true;
  const int H = std::min(frame.height, format_.pixels_per_column);
  const std::size_t W = static_cast<std::size_t>(frame.width);
  const FastField range(format_.range_mm), signal(format_.signal), refl(format_.reflectivity), nir(format_.near_ir);
  // The fast path reads 8 bytes from each field's first byte: the last pixel's reads must stay
  // inside the payload, and the fields must fit a 64-bit word.
  std::size_t reach = 0;
  for (const BitField* f : {&format_.range_mm, &format_.signal, &format_.reflectivity, &format_.near_ir})
    if (f->present()) reach = std::max(reach, static_cast<std::size_t>(f->offset_bits / 8) + 8);
  const bool fast = std::endian::native == std::endian::little && range.fits_in_word(format_.range_mm) &&
                    signal.fits_in_word(format_.signal) && refl.fits_in_word(format_.reflectivity) &&
                    nir.fits_in_word(format_.near_ir) && H > 0 &&
                    format_.pixel_offset(c, H - 1) + reach <= payload.size();
  if (fast) {
    const uint8_t* px = payload.data() + format_.pixel_offset(c, 0);
    const bool want_signal = !frame.signal.empty() && signal.present, want_refl = !frame.reflectivity.empty() && refl.present,
               want_nir = !frame.near_ir.empty() && nir.present;
    for (int row = 0; row < H; ++row, px += format_.pixel_bytes) {
      const std::size_t i = static_cast<std::size_t>(row) * W + static_cast<std::size_t>(m);
      frame.range_mm[i] = range.present ? static_cast<uint32_t>(range.read(px)) : 0u;
      if (!frame.signal.empty()) frame.signal[i] = want_signal ? static_cast<uint16_t>(signal.read(px)) : 0;
      if (!frame.reflectivity.empty()) frame.reflectivity[i] = want_refl ? static_cast<uint8_t>(refl.read(px)) : 0;
      if (!frame.near_ir.empty()) frame.near_ir[i] = want_nir ? static_cast<uint16_t>(nir.read(px)) : 0;
    }
    return true;
  }
  for (int row = 0; row < H; ++row) {
    const uint8_t* px = payload.data() + format_.pixel_offset(c, row);
    const std::size_t i = static_cast<std::size_t>(row) * W + static_cast<std::size_t>(m);
    frame.range_mm[i] = static_cast<uint32_t>(format_.range_mm.read(px));
    if (!frame.signal.empty()) frame.signal[i] = static_cast<uint16_t>(format_.signal.read(px));
    if (!frame.reflectivity.empty()) frame.reflectivity[i] = static_cast<uint8_t>(format_.reflectivity.read(px));
    if (!frame.near_ir.empty()) frame.near_ir[i] = static_cast<uint16_t>(format_.near_ir.read(px));
  }
  return true;
}

}  // namespace lvo::ouster
