#pragma once
// Lidar packets -> complete staggered frames (FORMATS.md 3.3, SDK ScanBatcher behaviour):
// a new frame starts when frame_id changes; eUDP packets with a foreign init_id are dropped;
// a frame missing more than max_missing_column_fraction of its column_window is dropped with
// a warning, otherwise kept with the missing columns marked invalid.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "lvo/ouster/packet_decoder.hpp"
#include "lvo/ouster/raw_frame.hpp"

namespace lvo::ouster {

struct BatcherStats {
  uint64_t packets_accepted = 0;
  uint64_t packets_wrong_init_id = 0;
  uint64_t columns_out_of_range = 0;  ///< measurement id >= W
  uint64_t frames_emitted = 0;
  uint64_t frames_dropped = 0;        ///< too incomplete
  uint32_t last_foreign_init_id = 0;
};

class ScanBatcher {
 public:
  /// source_name is only used in warnings.
  ScanBatcher(std::shared_ptr<const SensorInfo> sensor, double max_missing_column_fraction,
              std::string source_name = {});

  /// Feeds one UDP payload of the lidar port. Returns false (and ignores it) if it has the
  /// wrong size or init_id. Frames completed by it are appended to `done`.
  bool add_packet(std::span<const uint8_t> payload, std::vector<RawFrame>& done);
  /// End of input: the frame in progress, if any and complete enough.
  std::optional<RawFrame> flush();

  /// Number of window columns of `frame` that arrived with a valid status.
  int window_columns_ok(const RawFrame& frame) const;

  const PacketDecoder& decoder() const { return decoder_; }
  const BatcherStats& stats() const { return stats_; }

 private:
  void finish(std::vector<RawFrame>& done);

  std::shared_ptr<const SensorInfo> sensor_;
  PacketDecoder decoder_;
  double max_missing_fraction_;
  std::string source_name_;
  RawFrame current_;
  bool in_frame_ = false;
  BatcherStats stats_;
};

}  // namespace lvo::ouster
