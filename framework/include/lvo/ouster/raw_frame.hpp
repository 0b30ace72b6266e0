#pragma once
// One frame of decoded packet fields, STAGGERED (column = measurement id), in the SDK's native
// element types so its digests (FORMATS.md 3.6) can be checked bit for bit.
#include <cstdint>
#include <vector>

#include "lvo/sensor_info.hpp"

namespace lvo::ouster {

struct RawFrame {
  int height = 0;  ///< H
  int width = 0;   ///< W
  uint32_t frame_id = 0;

  // H*W, row-major (row = beam), first return only. Channels the profile lacks are empty.
  std::vector<uint32_t> range_mm;       ///< mm (RNG15 already x8)
  std::vector<uint16_t> signal;
  std::vector<uint8_t> reflectivity;
  std::vector<uint16_t> near_ir;        ///< RNG15 already x16

  // W entries by measurement id; zero where the column never arrived.
  std::vector<uint64_t> timestamp_ns;
  std::vector<uint16_t> measurement_id;
  std::vector<uint64_t> status;
  std::vector<uint64_t> encoder_count;  ///< 0 for non-LEGACY profiles
  std::vector<uint8_t> received;        ///< 1 = a packet carried this column

  /// Sizes all arrays for an H x W frame of the given profile and zeroes them.
  void reset(int height_px, int width_px, UdpProfile profile, uint32_t frame);
  /// Column arrived with status bit 0 set (the SDK's validity test).
  bool column_ok(int m) const { return received[m] && (status[m] & 1u); }
};

}  // namespace lvo::ouster
