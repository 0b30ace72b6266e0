#pragma once
// The inverse of packet_decoder: one STAGGERED RawFrame -> the lidar UDP payloads a sensor would
// send for it, written through the same PacketFormat table the decoder reads (FORMATS.md 3.2).
// Used by the simulator; reusable by converters that re-packetize scans.
#include <cstdint>
#include <vector>

#include "lvo/ouster/packet_format.hpp"
#include "lvo/ouster/raw_frame.hpp"

namespace lvo::ouster {

/// Fields of the eUDP packet header that come from the sensor, not from the frame.
struct PacketIdentity {
  uint32_t init_id = 0;   ///< metadata initialization_id (24 bits)
  uint64_t prod_sn = 0;   ///< serial number (40 bits)
  uint16_t packet_type = 1;  ///< lidar data packet
};

/// The value a field can carry closest to `value`: rounded to a multiple of the field's
/// multiplier (RNG15 range: 8 mm, near-IR: 16) and clamped to its width. 0 if the field is absent.
uint64_t representable_value(const BitField& field, uint64_t value);

/// Rounds/clamps every pixel field of `frame` in place to what `format` can carry, so that
/// encode -> decode gives back exactly the frame. Channels the profile lacks are cleared.
void quantize_to_format(RawFrame& frame, const PacketFormat& format);

/// The profile's "column valid" status word (eUDP: 1; LEGACY block status 0xFFFFFFFF).
uint64_t valid_column_status(const PacketFormat& format);

/// Encodes one frame into W / columns_per_packet payloads, packet p carrying measurement ids
/// p*cpp .. p*cpp+cpp-1 in that order. Header fields per column (timestamp, measurement id,
/// status, encoder count) come from the frame's per-column arrays; frame_id from frame.frame_id
/// (truncated to the field's width). Pixels of columns whose status is not valid are written as
/// zeros, as a sensor does. Values are rounded/clamped as in representable_value. Throws
/// InputError when the frame's size does not match the format or W is not a multiple of
/// columns_per_packet.
std::vector<std::vector<uint8_t>> encode_frame(const RawFrame& frame, const PacketFormat& format,
                                               const PacketIdentity& identity);

}  // namespace lvo::ouster
