#include "lvo/ouster/scan_builder.hpp"

#include <cmath>

#include "lvo/ouster/destagger.hpp"

namespace lvo::ouster {

std::vector<int64_t> fill_column_timestamps(const RawFrame& raw, double frame_rate_hz) {
  const int W = raw.width;
  std::vector<int64_t> ts(static_cast<std::size_t>(W), 0);
  const double spacing_ns = frame_rate_hz > 0.0 && W > 0 ? 1e9 / (frame_rate_hz * W) : 0.0;
  int first_valid = -1;
  for (int m = 0; m < W; ++m)
    if (raw.column_ok(m)) {
      first_valid = m;
      break;
    }
  if (first_valid < 0) return ts;
  int ref = first_valid;
  for (int m = 0; m < W; ++m) {
    if (raw.column_ok(m)) {
      ref = m;
      ts[m] = static_cast<int64_t>(raw.timestamp_ns[m]);
    } else {
      // Before the first valid column ref is first_valid (m - ref < 0): extrapolate backwards.
      ts[m] = static_cast<int64_t>(raw.timestamp_ns[ref]) + std::llround((m - ref) * spacing_ns);
    }
  }
  return ts;
}

// One pass per row over the staggered fields, writing every channel straight to its
// destaggered place (no temporaries, no modulo per pixel). The arithmetic is the same as
// destagger() after cartesian(): range_m = float(range_mm * 0.001), xyz = float(r * 0.001 *
// direction + offset) for valid pixels, zeros elsewhere.
LidarScan make_lidar_scan(const RawFrame& raw, const std::shared_ptr<const SensorInfo>& sensor, const XyzLut& lut,
                          uint64_t scan_index) {
  LidarScan scan;
  const int H = raw.height, W = raw.width;
  const auto n = static_cast<std::size_t>(H) * static_cast<std::size_t>(W);
  scan.height = H;
  scan.width = W;
  scan.frame_id = raw.frame_id;
  scan.scan_index = scan_index;
  scan.sensor = sensor;
  const std::vector<int>& shifts = sensor->pixel_shift_by_row;

  scan.column_valid.resize(static_cast<std::size_t>(W));
  for (int m = 0; m < W; ++m) scan.column_valid[m] = raw.column_ok(m) ? 1 : 0;
  scan.column_timestamp_ns = fill_column_timestamps(raw, sensor->frame_rate_hz);

  scan.range_m.assign(n, 0.0f);
  scan.valid.assign(n, 0);
  scan.xyz_m.assign(n * 3, 0.0f);
  const bool has_signal = !raw.signal.empty(), has_nir = !raw.near_ir.empty(), has_refl = !raw.reflectivity.empty();
  if (has_signal) scan.signal.assign(n, 0);
  if (has_nir) scan.near_ir.assign(n, 0);
  if (has_refl) scan.reflectivity.assign(n, 0);
  const bool lut_ok = lut.direction.size() >= 3 * n && lut.offset_m.size() >= 3 * n;
  const uint8_t* column_valid = scan.column_valid.data();

  // Rows without a shift entry stay zero, as destagger() leaves them.
  for (int u = 0; u < H && static_cast<std::size_t>(u) < shifts.size(); ++u) {
    const std::size_t row = static_cast<std::size_t>(u) * static_cast<std::size_t>(W);
    const int shift = destaggered_column(0, shifts[u], W);  // in [0, W)
    const uint32_t* range_mm = raw.range_mm.data() + row;
    // Staggered column m goes to m + shift, wrapping once: two contiguous runs.
    for (int m = 0, d = shift; m < W; ++m, d = (d + 1 == W) ? 0 : d + 1) {
      const std::size_t src = row + static_cast<std::size_t>(m), dst = row + static_cast<std::size_t>(d);
      if (has_signal) scan.signal[dst] = raw.signal[src];
      if (has_nir) scan.near_ir[dst] = raw.near_ir[src];
      if (has_refl) scan.reflectivity[dst] = raw.reflectivity[src];
      const uint32_t r = range_mm[m];
      if (r == 0 || !column_valid[m]) continue;
      scan.valid[dst] = 1;
      scan.range_m[dst] = static_cast<float>(r * 0.001);
      if (!lut_ok) continue;
      const double r_m = r * 0.001;
      for (int c = 0; c < 3; ++c)
        scan.xyz_m[3 * dst + c] = static_cast<float>(r_m * lut.direction[3 * src + c] + lut.offset_m[3 * src + c]);
    }
  }
  return scan;
}

}  // namespace lvo::ouster
