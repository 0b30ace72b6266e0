#include "lvo/ouster/scan_batcher.hpp"

#include <spdlog/spdlog.h>

namespace lvo::ouster {

ScanBatcher::ScanBatcher(std::shared_ptr<const SensorInfo> sensor, double max_missing_column_fraction,
                         std::string source_name)
    : sensor_(std::move(sensor)),
      decoder_(*sensor_),
      max_missing_fraction_(max_missing_column_fraction),
      source_name_(std::move(source_name)) {}

int ScanBatcher::window_columns_ok(const RawFrame& frame) const {
  int ok = 0;
  for (int m = 0; m < frame.width; ++m)
    if (sensor_->in_column_window(m) && frame.column_ok(m)) ++ok;
  return ok;
}

void ScanBatcher::finish(std::vector<RawFrame>& done) {
  if (!in_frame_) return;
  in_frame_ = false;
  const int expected = sensor_->column_window_size();
  const int missing = expected - window_columns_ok(current_);
  const double fraction = expected > 0 ? static_cast<double>(missing) / expected : 1.0;
  if (fraction > max_missing_fraction_) {
    ++stats_.frames_dropped;
    spdlog::warn("{}: dropping frame {}: {} of {} column_window columns missing ({:.1f}% > {:.1f}% allowed)",
                 source_name_, current_.frame_id, missing, expected, 100.0 * fraction,
                 100.0 * max_missing_fraction_);
    return;
  }
  if (missing > 0)
    spdlog::debug("{}: frame {} kept with {} missing columns", source_name_, current_.frame_id, missing);
  ++stats_.frames_emitted;
  done.push_back(std::move(current_));
}

bool ScanBatcher::add_packet(std::span<const uint8_t> payload, std::vector<RawFrame>& done) {
  const PacketCheck check = decoder_.check(payload);
  if (check == PacketCheck::WrongSize) return false;
  if (check == PacketCheck::WrongInitId) {
    if (stats_.packets_wrong_init_id++ == 0)
      spdlog::warn("{}: ignoring lidar packets with init_id {} (metadata initialization_id is {}); is the "
                   "metadata from the same sensor session?",
                   source_name_, decoder_.init_id(payload), sensor_->initialization_id);
    stats_.last_foreign_init_id = decoder_.init_id(payload);
    return false;
  }
  ++stats_.packets_accepted;
  const PacketFormat& f = decoder_.format();
  for (int c = 0; c < f.columns_per_packet; ++c) {
    const ColumnHeader h = decoder_.column(payload, c);
    if (h.measurement_id >= sensor_->columns_per_frame) {
      ++stats_.columns_out_of_range;
      continue;
    }
    if (in_frame_ && h.frame_id != current_.frame_id) finish(done);
    if (!in_frame_) {
      current_.reset(sensor_->pixels_per_column, sensor_->columns_per_frame, sensor_->udp_profile, h.frame_id);
      in_frame_ = true;
    }
    decoder_.write_column(payload, c, h, current_);
  }
  return true;
}

std::optional<RawFrame> ScanBatcher::flush() {
  std::vector<RawFrame> done;
  finish(done);
  if (done.empty()) return std::nullopt;
  return std::move(done.front());
}

}  // namespace lvo::ouster
