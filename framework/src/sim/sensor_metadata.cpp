#include "lvo/sim/sensor_metadata.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

namespace lvo::sim {

SensorInfo nominal_os1_128() {
  SensorInfo s;
  s.source_path = "lidarvo nominal OS-1-128";
  s.prod_line = "OS-1-128";
  s.prod_sn = "990000000001";
  s.fw_rev = "v2.5.0";
  s.lidar_mode = "1024x10";
  s.initialization_id = 0x5A1D05;
  s.pixels_per_column = 128;
  s.columns_per_frame = 1024;
  s.columns_per_packet = 16;
  s.frame_rate_hz = 10.0;
  s.column_window = {0, 1023};
  s.udp_profile = UdpProfile::Rng19Rfl8Sig16Nir16;
  s.udp_port_lidar = 7502;
  s.udp_port_imu = 7503;
  const int H = s.pixels_per_column;
  static constexpr double kAzimuth_deg[4] = {4.23, 1.41, -1.41, -4.23};
  static constexpr int kShift[4] = {12, 4, -4, -12};
  for (int i = 0; i < H; ++i) {
    // Uniform 45 deg fan with a small fixed ripple: real units are calibrated per beam and are
    // never exactly uniform (the ripple is a fixed pattern, part of the "unit", not of a seed).
    s.beam_altitude_angles_deg.push_back(22.5 - 45.0 * i / (H - 1) + 0.035 * std::sin(0.9 * i));
    s.beam_azimuth_angles_deg.push_back(kAzimuth_deg[i % 4] + 0.025 * std::cos(1.3 * i));
    s.pixel_shift_by_row.push_back(kShift[i % 4]);
  }
  s.lidar_origin_to_beam_origin_mm = 15.806;
  s.beam_to_lidar_transform = {1, 0, 0, 15.806, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  s.lidar_to_sensor_transform = {-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 36.18, 0, 0, 0, 1};
  s.imu_to_sensor_transform = {1, 0, 0, 6.253, 0, 1, 0, -11.775, 0, 0, 1, 7.645, 0, 0, 0, 1};
  return s;
}

double destagger_misalignment_columns(const SensorInfo& s) {
  const int H = s.pixels_per_column, W = s.columns_per_frame;
  if (H <= 0 || W <= 0 || s.pixel_shift_by_row.size() != static_cast<std::size_t>(H)) return 1e9;
  const bool per_pixel = s.beam_azimuth_angles_deg.size() == static_cast<std::size_t>(H) * static_cast<std::size_t>(W);
  std::vector<double> residual(static_cast<std::size_t>(H));
  for (int u = 0; u < H; ++u) {
    const double az = s.beam_azimuth_angles_deg[per_pixel ? static_cast<std::size_t>(u) * W : static_cast<std::size_t>(u)];
    residual[u] = s.pixel_shift_by_row[u] - az * W / 360.0;
  }
  std::vector<double> sorted = residual;
  std::nth_element(sorted.begin(), sorted.begin() + H / 2, sorted.end());
  const double c = sorted[H / 2];
  double worst = 0;
  for (const double r : residual) worst = std::max(worst, std::abs(r - c));
  return worst;
}

namespace {

std::string number(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back exactly
  return std::string(buf, res.ptr);
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;  // no control characters in our strings
    out += c;
  }
  return out + "\"";
}

template <typename Range>
std::string array(const Range& values) {
  std::string out = "[";
  for (const auto& v : values) out += (out.size() > 1 ? ", " : "") + number(static_cast<double>(v));
  return out + "]";
}

}  // namespace

std::string metadata_json(const SensorInfo& s, const std::string& note) {
  const std::string profile = quoted(to_string(s.udp_profile));
  const std::string fps = number(s.frame_rate_hz);
  std::ostringstream j;
  j << "{\n"
    << "  \"sensor_info\": {\n"
    << "    \"prod_line\": " << quoted(s.prod_line) << ",\n"
    << "    \"prod_pn\": \"lidarvo-sim\",\n"
    << "    \"prod_sn\": " << quoted(s.prod_sn) << ",\n"
    << "    \"build_rev\": " << quoted(s.fw_rev) << ",\n"
    << "    \"build_date\": \"2024-01-01T00:00:00Z\",\n"
    << "    \"image_rev\": \"lidarvo-sim\",\n"
    << "    \"initialization_id\": " << s.initialization_id << ",\n"
    << "    \"status\": \"RUNNING\"\n  },\n"
    << "  \"beam_intrinsics\": {\n"
    << "    \"beam_altitude_angles\": " << array(s.beam_altitude_angles_deg) << ",\n"
    << "    \"beam_azimuth_angles\": " << array(s.beam_azimuth_angles_deg) << ",\n"
    << "    \"lidar_origin_to_beam_origin_mm\": " << number(s.lidar_origin_to_beam_origin_mm) << ",\n"
    << "    \"beam_to_lidar_transform\": " << array(s.beam_to_lidar_transform) << "\n  },\n"
    << "  \"imu_intrinsics\": {\"imu_to_sensor_transform\": " << array(s.imu_to_sensor_transform) << "},\n"
    << "  \"lidar_intrinsics\": {\"lidar_to_sensor_transform\": " << array(s.lidar_to_sensor_transform) << "},\n"
    << "  \"config_params\": {\n"
    << "    \"lidar_mode\": " << quoted(s.lidar_mode) << ",\n"
    << "    \"udp_profile_lidar\": " << profile << ",\n"
    << "    \"udp_profile_imu\": \"LEGACY\",\n"
    << "    \"columns_per_packet\": " << s.columns_per_packet << ",\n"
    << "    \"azimuth_window\": [0, 360000],\n"
    << "    \"timestamp_mode\": \"TIME_FROM_INTERNAL_OSC\",\n"
    << "    \"operating_mode\": \"NORMAL\",\n"
    << "    \"signal_multiplier\": 1,\n"
    << "    \"udp_dest\": \"169.254.0.1\",\n"
    << "    \"udp_port_lidar\": " << s.udp_port_lidar << ",\n"
    << "    \"udp_port_imu\": " << s.udp_port_imu << "\n  },\n"
    << "  \"lidar_data_format\": {\n"
    << "    \"pixels_per_column\": " << s.pixels_per_column << ",\n"
    << "    \"columns_per_packet\": " << s.columns_per_packet << ",\n"
    << "    \"columns_per_frame\": " << s.columns_per_frame << ",\n"
    << "    \"pixel_shift_by_row\": " << array(s.pixel_shift_by_row) << ",\n"
    << "    \"column_window\": [" << s.column_window[0] << ", " << s.column_window[1] << "],\n"
    << "    \"udp_profile_lidar\": " << profile << ",\n"
    << "    \"udp_profile_imu\": \"LEGACY\",\n"
    << "    \"fps\": " << fps << "\n  },\n"
    << "  \"calibration_status\": {\"reflectivity\": {\"valid\": true, \"timestamp\": \"2024-01-01T00:00:00\"}},\n"
    << "  \"user_data\": " << quoted(note) << "\n"
    << "}\n";
  return j.str();
}

}  // namespace lvo::sim
