#pragma once
// Byte/bit layout of Ouster lidar UDP packets per profile (FORMATS.md 3.2). One table drives
// both reading (packet_decoder) and, later, writing (a simulator), so the layout lives only here.
#include <cstddef>
#include <cstdint>
#include <span>

#include "lvo/sensor_info.hpp"

namespace lvo::ouster {

/// An unsigned little-endian bit field at a bit offset from a base (packet, column or pixel
/// start). width_bits == 0 means "not in this profile". Value in the data = raw * multiplier.
struct BitField {
  int offset_bits = 0;
  int width_bits = 0;
  uint32_t multiplier = 1;

  bool present() const { return width_bits > 0; }
  /// Bytes from the base needed to read the field.
  std::size_t end_byte() const { return static_cast<std::size_t>(offset_bits + width_bits + 7) / 8; }
  /// Reads the field (scaled by multiplier). The caller guarantees end_byte() bytes at base.
  uint64_t read(const uint8_t* base) const;
  /// Writes value / multiplier into the field, leaving the other bits untouched.
  void write(uint8_t* base, uint64_t value) const;
};

/// Which packet header carries frame_id / init_id.
enum class PacketHeaderKind {
  None,      ///< LEGACY: no packet header, frame_id per column
  Standard,  ///< eUDP: u16 packet_type, u16 frame_id, u24 init_id, u40 prod_sn
  Fusa,      ///< FUSA: u8 packet_type, u24 init_id, u32 frame_id, u40 prod_sn
};

/// Complete layout of one lidar packet for a (profile, H, columns_per_packet) triple.
struct PacketFormat {
  UdpProfile profile = UdpProfile::Legacy;
  PacketHeaderKind header_kind = PacketHeaderKind::None;
  int pixels_per_column = 0;
  int columns_per_packet = 16;

  std::size_t packet_header_bytes = 0;
  std::size_t column_header_bytes = 0;
  std::size_t pixel_bytes = 0;
  std::size_t column_footer_bytes = 0;
  std::size_t packet_footer_bytes = 0;

  // Packet header fields (offsets from the packet start); absent for LEGACY.
  BitField packet_type, packet_frame_id, init_id, prod_sn;
  // Column fields (offsets from the column start, header + pixels + footer).
  BitField timestamp_ns, measurement_id, column_frame_id, encoder_count, column_status;
  // Pixel fields of the first return (offsets from the pixel start).
  BitField range_mm, reflectivity, signal, near_ir;

  std::size_t column_bytes() const {
    return column_header_bytes + static_cast<std::size_t>(pixels_per_column) * pixel_bytes + column_footer_bytes;
  }
  std::size_t packet_bytes() const {
    return packet_header_bytes + static_cast<std::size_t>(columns_per_packet) * column_bytes() + packet_footer_bytes;
  }
  std::size_t column_offset(int column) const {
    return packet_header_bytes + static_cast<std::size_t>(column) * column_bytes();
  }
  std::size_t pixel_offset(int column, int row) const {
    return column_offset(column) + column_header_bytes + static_cast<std::size_t>(row) * pixel_bytes;
  }
  /// Frame id of a packet (eUDP) or of one of its columns (LEGACY). payload must be packet_bytes().
  uint32_t frame_id(std::span<const uint8_t> payload, int column) const;
};

/// Builds the layout; throws InputError when the packet would exceed 65535 bytes or H < 1.
PacketFormat make_packet_format(UdpProfile profile, int pixels_per_column, int columns_per_packet);
/// Shortcut using the sensor's profile, H and columns_per_packet.
PacketFormat make_packet_format(const SensorInfo& sensor);

}  // namespace lvo::ouster
