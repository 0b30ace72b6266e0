#pragma once
// One lidar UDP payload -> column headers and pixel fields, using the PacketFormat table.
// Every read is bounds-checked against the payload size first.
#include <cstdint>
#include <span>

#include "lvo/ouster/packet_format.hpp"
#include "lvo/ouster/raw_frame.hpp"

namespace lvo::ouster {

struct ColumnHeader {
  uint64_t timestamp_ns = 0;
  uint16_t measurement_id = 0;
  uint32_t frame_id = 0;  ///< per column for LEGACY, copied from the packet header otherwise
  uint64_t status = 0;
  uint64_t encoder_count = 0;
  bool valid() const { return status & 1u; }
};

enum class PacketCheck { Ok, WrongSize, WrongInitId };

class PacketDecoder {
 public:
  /// expected_init_id: the metadata's initialization_id; 0 disables the check.
  PacketDecoder(PacketFormat format, uint32_t expected_init_id, int columns_per_frame);
  explicit PacketDecoder(const SensorInfo& sensor);

  const PacketFormat& format() const { return format_; }

  /// Ok if the payload has exactly the layout's size and (eUDP) the expected init_id.
  PacketCheck check(std::span<const uint8_t> payload) const;
  /// init_id of an eUDP packet (0 for LEGACY). Requires check() != WrongSize.
  uint32_t init_id(std::span<const uint8_t> payload) const;
  /// Header of column c (0 <= c < columns_per_packet). Requires check() != WrongSize.
  ColumnHeader column(std::span<const uint8_t> payload, int c) const;
  /// Stores column c into frame at its measurement id: header fields always, pixels only when
  /// the column is valid (invalid columns keep zeros, as the SDK does). False if the
  /// measurement id is outside the frame (the column is then ignored).
  bool write_column(std::span<const uint8_t> payload, int c, const ColumnHeader& header, RawFrame& frame) const;

 private:
  PacketFormat format_;
  uint32_t expected_init_id_ = 0;
  int columns_per_frame_ = 0;
};

}  // namespace lvo::ouster
