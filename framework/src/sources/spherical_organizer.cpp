#include "lvo/sources/spherical_organizer.hpp"

#include <cmath>

#include <fmt/format.h>

#include "lvo/errors.hpp"

namespace lvo::sources {

BeamModel resolve_beam_model(BeamModel m, const std::string& format) {
  const bool kitti = format == "kitti";
  if (m.rows == 0) m.rows = kitti ? 64 : 128;
  if (m.columns == 0) m.columns = 1024;
  // HDL-64E (KITTI): +2 deg .. -24.8 deg. OS1-128-like default for other clouds: +/-22.5 deg.
  if (std::isnan(m.fov_up_deg)) m.fov_up_deg = kitti ? 2.0 : 22.5;
  if (std::isnan(m.fov_down_deg)) m.fov_down_deg = kitti ? -24.8 : -22.5;
  if (m.frame_rate_hz == 0.0) m.frame_rate_hz = 10.0;
  if (m.rows < 2 || m.rows > 4096) throw ConfigError(fmt::format("beam model: rows {} must be in 2..4096", m.rows));
  if (m.columns < 16 || m.columns > 16384) throw ConfigError(fmt::format("beam model: columns {} must be in 16..16384", m.columns));
  if (!(m.fov_up_deg > m.fov_down_deg) || m.fov_up_deg > 90.0 || m.fov_down_deg < -90.0)
    throw ConfigError(fmt::format("beam model: need -90 <= fov_down ({}) < fov_up ({}) <= 90 degrees", m.fov_down_deg, m.fov_up_deg));
  if (!(m.frame_rate_hz > 0.0) || m.frame_rate_hz > 1000.0) throw ConfigError("beam model: frame rate must be in (0, 1000] Hz");
  return m;
}

SensorInfo beam_model_sensor(const BeamModel& m, const std::string& source_name) {
  SensorInfo s;
  s.source_path = source_name + " (beam model)";
  s.prod_line = fmt::format("spherical {}x{} ({:+.1f}..{:+.1f} deg)", m.rows, m.columns, m.fov_up_deg, m.fov_down_deg);
  s.pixels_per_column = m.rows;
  s.columns_per_frame = m.columns;
  s.columns_per_packet = 16;
  s.frame_rate_hz = m.frame_rate_hz;
  s.lidar_mode = fmt::format("{}x{}", m.columns, static_cast<int>(std::lround(m.frame_rate_hz)));
  s.column_window = {0, m.columns - 1};
  s.pixel_shift_by_row.assign(static_cast<std::size_t>(m.rows), 0);
  s.beam_altitude_angles_deg.resize(static_cast<std::size_t>(m.rows));
  for (int u = 0; u < m.rows; ++u)
    s.beam_altitude_angles_deg[u] = m.fov_up_deg + (m.fov_down_deg - m.fov_up_deg) * u / (m.rows - 1);
  s.beam_azimuth_angles_deg.assign(static_cast<std::size_t>(m.rows), 0.0);
  s.beam_to_lidar_transform = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  // Clouds are in a forward-looking frame: lidar frame = it turned 180 deg about Z (Ouster convention).
  s.lidar_to_sensor_transform = {-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  s.imu_to_sensor_transform = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  s.udp_profile = UdpProfile::Legacy;
  return s;
}

namespace {
uint16_t to_u16(float v) { return !(v > 0) ? 0 : v >= 65535.0f ? 65535 : static_cast<uint16_t>(std::lround(v)); }

/// KITTI-converted clouds store intensity as 0..1; photon-count style channels use the integer scale.
float unit_scale(const std::vector<float>& v) {
  float mx = 0.0f;
  for (float x : v) mx = std::max(mx, x);
  return mx > 0.0f && mx <= 1.0f ? 255.0f : 1.0f;
}
}  // namespace

LidarScan organize_points(const PointSet& pts, const BeamModel& m, const std::shared_ptr<const SensorInfo>& sensor,
                          int64_t scan_time_ns, uint64_t scan_index, OrganizeStats* stats) {
  const int H = m.rows, W = m.columns;
  const auto n = static_cast<std::size_t>(H) * W;
  LidarScan s;
  s.height = H;
  s.width = W;
  s.scan_index = scan_index;
  s.frame_id = static_cast<uint32_t>(scan_index);
  s.sensor = sensor;
  s.range_m.assign(n, 0.0f);
  s.xyz_m.assign(3 * n, 0.0f);
  s.valid.assign(n, 0);
  const bool sig = pts.signal.size() == pts.size(), refl = pts.reflectivity.size() == pts.size(),
             nir = pts.near_ir.size() == pts.size(), ring = pts.ring.size() == pts.size();
  if (sig) s.signal.assign(n, 0);
  if (refl) s.reflectivity.assign(n, 0);
  if (nir) s.near_ir.assign(n, 0);
  const float sig_scale = sig ? unit_scale(pts.signal) : 1.0f, nir_scale = nir ? unit_scale(pts.near_ir) : 1.0f;
  s.column_valid.assign(static_cast<std::size_t>(W), 0);
  s.column_timestamp_ns.resize(static_cast<std::size_t>(W));
  for (int c = 0; c < W; ++c) s.column_timestamp_ns[c] = scan_time_ns + std::llround(c * 1e9 / (m.frame_rate_hz * W));

  OrganizeStats st;
  st.points = pts.size();
  const double rows_per_rad = (H - 1) / ((m.fov_up_deg - m.fov_down_deg) * M_PI / 180.0);
  const double up_rad = m.fov_up_deg * M_PI / 180.0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double x = pts.xyz[3 * i], y = pts.xyz[3 * i + 1], z = pts.xyz[3 * i + 2];
    const double r = std::sqrt(x * x + y * y + z * z);
    if (!std::isfinite(r) || r < 1e-3) {
      ++st.invalid;
      continue;
    }
    int u;
    if (ring) {
      u = pts.ring[i];
    } else {
      u = static_cast<int>(std::lround((up_rad - std::asin(z / r)) * rows_per_rad));
    }
    const double az_lidar = std::atan2(-y, -x);  // sensor -> lidar frame: 180 deg about Z
    double c = (1.0 - az_lidar / (2.0 * M_PI)) * W;
    int v = static_cast<int>(std::lround(c)) % W;
    if (v < 0) v += W;
    if (u < 0 || u >= H) {
      ++st.outside_fov;
      continue;
    }
    const std::size_t k = static_cast<std::size_t>(u) * W + v;
    if (s.valid[k] && s.range_m[k] <= r) {
      ++st.occluded;
      continue;
    }
    if (s.valid[k]) ++st.occluded;
    s.valid[k] = 1;
    s.column_valid[v] = 1;
    s.range_m[k] = static_cast<float>(r);
    s.xyz_m[3 * k] = static_cast<float>(x), s.xyz_m[3 * k + 1] = static_cast<float>(y), s.xyz_m[3 * k + 2] = static_cast<float>(z);
    if (sig) s.signal[k] = to_u16(pts.signal[i] * sig_scale);
    if (refl) s.reflectivity[k] = to_u16(pts.reflectivity[i]);
    if (nir) s.near_ir[k] = to_u16(pts.near_ir[i] * nir_scale);
  }
  for (std::size_t k = 0; k < n; ++k) st.placed += s.valid[k];
  if (stats) *stats = st;
  return s;
}

}  // namespace lvo::sources
