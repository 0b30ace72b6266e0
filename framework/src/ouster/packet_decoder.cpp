#include "lvo/ouster/packet_decoder.hpp"

#include <algorithm>

namespace lvo::ouster {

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
