#include "lvo/ouster/raw_frame.hpp"

namespace lvo::ouster {

void RawFrame::reset(int height_px, int width_px, UdpProfile profile, uint32_t frame) {
  height = height_px;
  width = width_px;
  frame_id = frame;
  const auto n = static_cast<std::size_t>(height_px) * static_cast<std::size_t>(width_px);
  const auto w = static_cast<std::size_t>(width_px);
  range_mm.assign(n, 0);
  signal.assign(profile_has_signal(profile) ? n : 0, 0);
  reflectivity.assign(profile_has_reflectivity(profile) ? n : 0, 0);
  near_ir.assign(profile_has_near_ir(profile) ? n : 0, 0);
  timestamp_ns.assign(w, 0);
  measurement_id.assign(w, 0);
  status.assign(w, 0);
  encoder_count.assign(w, 0);
  received.assign(w, 0);
}

}  // namespace lvo::ouster
