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
  const std::span<const int> shifts(sensor->pixel_shift_by_row);

  scan.column_valid.resize(static_cast<std::size_t>(W));
  for (int m = 0; m < W; ++m) scan.column_valid[m] = raw.column_ok(m) ? 1 : 0;
  scan.column_timestamp_ns = fill_column_timestamps(raw, sensor->frame_rate_hz);

  std::vector<float> range_m(n);
  std::vector<uint8_t> valid(n);
  for (std::size_t k = 0; k < n; ++k) {
    const bool ok = raw.range_mm[k] > 0 && scan.column_valid[k % static_cast<std::size_t>(W)];
    valid[k] = ok ? 1 : 0;
    range_m[k] = ok ? static_cast<float>(raw.range_mm[k] * 0.001) : 0.0f;
  }
  scan.range_m = destaggered(range_m, H, W, shifts);
  scan.valid = destaggered(valid, H, W, shifts);
  scan.signal = destaggered(raw.signal, H, W, shifts);
  scan.near_ir = destaggered(raw.near_ir, H, W, shifts);
  if (!raw.reflectivity.empty()) {
    const std::vector<uint16_t> refl(raw.reflectivity.begin(), raw.reflectivity.end());
    scan.reflectivity = destaggered(refl, H, W, shifts);
  }

  std::vector<float> xyz(n * 3, 0.0f);
  cartesian(lut, raw.range_mm, xyz);
  for (std::size_t k = 0; k < n; ++k)
    if (!valid[k]) xyz[3 * k] = xyz[3 * k + 1] = xyz[3 * k + 2] = 0.0f;
  scan.xyz_m.resize(n * 3);
  destagger<float>(xyz, scan.xyz_m, H, W, shifts, 3);
  return scan;
}

}  // namespace lvo::ouster
