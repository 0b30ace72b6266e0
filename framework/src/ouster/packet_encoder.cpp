#include "lvo/ouster/packet_encoder.hpp"

#include <algorithm>
#include <string>

#include "lvo/errors.hpp"

namespace lvo::ouster {

uint64_t representable_value(const BitField& field, uint64_t value) {
  if (!field.present()) return 0;
  const uint64_t m = field.multiplier;
  const uint64_t max_raw = field.width_bits >= 64 ? ~uint64_t{0} : (uint64_t{1} << field.width_bits) - 1;
  // Round to the nearest multiple (the decoder multiplies back), then clamp to the width.
  const uint64_t raw = std::min((value + m / 2) / m, max_raw);
  return raw * m;
}

uint64_t valid_column_status(const PacketFormat& format) {
  return format.header_kind == PacketHeaderKind::None ? 0xFFFFFFFFu : 1u;
}

namespace {

template <typename T>
void quantize_channel(std::vector<T>& values, const BitField& field) {
  if (!field.present()) {
    values.clear();
    return;
  }
  for (T& v : values) v = static_cast<T>(representable_value(field, v));
}

void check_frame_shape(const RawFrame& frame, const PacketFormat& format) {
  const auto n = static_cast<std::size_t>(frame.height) * static_cast<std::size_t>(frame.width);
  const auto w = static_cast<std::size_t>(frame.width);
  if (frame.height != format.pixels_per_column)
    throw InputError("encode_frame: frame has " + std::to_string(frame.height) + " rows, the packet format " +
                     std::to_string(format.pixels_per_column));
  if (frame.width <= 0 || frame.width % format.columns_per_packet != 0)
    throw InputError("encode_frame: frame width " + std::to_string(frame.width) +
                     " is not a positive multiple of columns_per_packet " + std::to_string(format.columns_per_packet));
  if (frame.range_mm.size() != n || frame.timestamp_ns.size() != w || frame.measurement_id.size() != w ||
      frame.status.size() != w || frame.encoder_count.size() != w)
    throw InputError("encode_frame: frame arrays do not match its " + std::to_string(frame.height) + " x " +
                     std::to_string(frame.width) + " size (use RawFrame::reset)");
  for (const std::size_t size : {frame.signal.size(), frame.reflectivity.size(), frame.near_ir.size()})
    if (size != 0 && size != n) throw InputError("encode_frame: a pixel channel has the wrong size");
}

bool status_valid(uint64_t status) { return status & 1u; }

void write_column(const RawFrame& frame, const PacketFormat& f, int m, uint8_t* column) {
  const auto um = static_cast<std::size_t>(m);
  f.timestamp_ns.write(column, frame.timestamp_ns[um]);
  f.measurement_id.write(column, frame.measurement_id[um]);
  f.column_frame_id.write(column, frame.frame_id);
  f.encoder_count.write(column, frame.encoder_count[um]);
  f.column_status.write(column, frame.status[um]);
  if (!status_valid(frame.status[um])) return;  // invalid columns carry zeros (buffer is zeroed)
  const std::size_t W = static_cast<std::size_t>(frame.width);
  for (int row = 0; row < f.pixels_per_column; ++row) {
    uint8_t* px = column + f.column_header_bytes + static_cast<std::size_t>(row) * f.pixel_bytes;
    const std::size_t i = static_cast<std::size_t>(row) * W + um;
    f.range_mm.write(px, representable_value(f.range_mm, frame.range_mm[i]));
    if (!frame.signal.empty()) f.signal.write(px, representable_value(f.signal, frame.signal[i]));
    if (!frame.reflectivity.empty())
      f.reflectivity.write(px, representable_value(f.reflectivity, frame.reflectivity[i]));
    if (!frame.near_ir.empty()) f.near_ir.write(px, representable_value(f.near_ir, frame.near_ir[i]));
  }
}

}  // namespace

void quantize_to_format(RawFrame& frame, const PacketFormat& format) {
  quantize_channel(frame.range_mm, format.range_mm);
  quantize_channel(frame.signal, format.signal);
  quantize_channel(frame.reflectivity, format.reflectivity);
  quantize_channel(frame.near_ir, format.near_ir);
  const std::size_t W = static_cast<std::size_t>(frame.width);
  // The decoder keeps zeros for the pixels of invalid columns; so must the frame.
  for (std::size_t m = 0; m < W && m < frame.status.size(); ++m) {
    if (status_valid(frame.status[m])) continue;
    for (std::size_t row = 0; row < static_cast<std::size_t>(frame.height); ++row) {
      const std::size_t i = row * W + m;
      frame.range_mm[i] = 0;
      if (!frame.signal.empty()) frame.signal[i] = 0;
      if (!frame.reflectivity.empty()) frame.reflectivity[i] = 0;
      if (!frame.near_ir.empty()) frame.near_ir[i] = 0;
    }
  }
}

std::vector<std::vector<uint8_t>> encode_frame(const RawFrame& frame, const PacketFormat& f,
                                               const PacketIdentity& identity) {
  check_frame_shape(frame, f);
  const int packets = frame.width / f.columns_per_packet;
  std::vector<std::vector<uint8_t>> out(static_cast<std::size_t>(packets));
  for (int p = 0; p < packets; ++p) {
    std::vector<uint8_t>& payload = out[static_cast<std::size_t>(p)];
    payload.assign(f.packet_bytes(), 0);  // reserved bytes and the (CRC-less) footer stay zero
    f.packet_type.write(payload.data(), identity.packet_type);
    f.packet_frame_id.write(payload.data(), frame.frame_id);
    f.init_id.write(payload.data(), identity.init_id);
    f.prod_sn.write(payload.data(), identity.prod_sn);
    for (int c = 0; c < f.columns_per_packet; ++c)
      write_column(frame, f, p * f.columns_per_packet + c, payload.data() + f.column_offset(c));
  }
  return out;
}

}  // namespace lvo::ouster
