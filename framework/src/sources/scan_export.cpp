#include "lvo/sources/scan_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "lvo/ouster/destagger.hpp"

namespace lvo::sources {

namespace {

template <typename T>
void put(uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof v);
}

uint32_t to_mm(float range_m) { return range_m > 0 ? static_cast<uint32_t>(std::lround(static_cast<double>(range_m) * 1000.0)) : 0; }

std::string json_array(const auto& values) {
  std::string s = "[";
  for (std::size_t i = 0; i < values.size(); ++i) s += fmt::format("{}{}", i ? ", " : "", values[i]);
  return s + "]";
}

}  // namespace

rosbag::PointCloud2 make_ouster_cloud(const LidarScan& scan, const std::string& frame_id) {
  using rosbag::PointField;
  rosbag::PointCloud2 c;
  const int H = scan.height, W = scan.width;
  c.seq = static_cast<uint32_t>(scan.scan_index);
  const int64_t t0 = scan.timestamp_ns();
  c.stamp = rosbag::RosTime::from_ns(static_cast<uint64_t>(std::max<int64_t>(0, t0)));
  c.frame_id = frame_id;
  c.height = static_cast<uint32_t>(H);
  c.width = static_cast<uint32_t>(W);
  c.fields = {{"x", 0, PointField::Float32, 1},         {"y", 4, PointField::Float32, 1},
              {"z", 8, PointField::Float32, 1},         {"intensity", 16, PointField::Float32, 1},
              {"t", 20, PointField::Uint32, 1},         {"reflectivity", 24, PointField::Uint16, 1},
              {"ring", 26, PointField::Uint16, 1},      {"ambient", 28, PointField::Uint16, 1},
              {"range", 32, PointField::Uint32, 1}};
  c.point_step = 48;
  c.row_step = 48u * static_cast<uint32_t>(W);
  c.data.assign(static_cast<std::size_t>(c.row_step) * H, 0);
  c.is_dense = true;
  const std::vector<int> zero_shifts(static_cast<std::size_t>(H), 0);
  const std::vector<int>& shifts = scan.sensor ? scan.sensor->pixel_shift_by_row : zero_shifts;
  for (int u = 0; u < H; ++u)
    for (int v = 0; v < W; ++v) {
      const std::size_t k = static_cast<std::size_t>(u) * W + v;
      uint8_t* p = c.data.data() + k * 48;
      const int m = ouster::destaggered_column(v, -shifts[static_cast<std::size_t>(u)], W);
      if (scan.valid[k]) {
        put(p, scan.xyz_m[3 * k]);
        put(p + 4, scan.xyz_m[3 * k + 1]);
        put(p + 8, scan.xyz_m[3 * k + 2]);
        put(p + 32, to_mm(scan.range_m[k]));
      }
      put(p + 12, 1.0f);  // PCL_ADD_POINT4D padding, set to 1 by ouster-ros
      put(p + 16, scan.has_signal() ? static_cast<float>(scan.signal[k]) : 0.0f);
      put(p + 20, static_cast<uint32_t>(scan.column_timestamp_ns[static_cast<std::size_t>(m)] - t0));
      put(p + 24, scan.has_reflectivity() ? scan.reflectivity[k] : uint16_t{0});
      put(p + 26, static_cast<uint16_t>(u));
      put(p + 28, scan.has_near_ir() ? scan.near_ir[k] : uint16_t{0});
    }
  return c;
}

ouster::RawFrame scan_to_raw_frame(const LidarScan& scan, const SensorInfo& sensor) {
  ouster::RawFrame f;
  const int H = scan.height, W = scan.width;
  f.reset(H, W, sensor.udp_profile, scan.frame_id);
  for (int u = 0; u < H; ++u)
    for (int v = 0; v < W; ++v) {
      const std::size_t k = static_cast<std::size_t>(u) * W + v;
      const int m = ouster::destaggered_column(v, -sensor.pixel_shift_by_row[static_cast<std::size_t>(u)], W);
      const std::size_t s = static_cast<std::size_t>(u) * W + m;
      f.range_mm[s] = scan.valid[k] ? to_mm(scan.range_m[k]) : 0;
      if (!f.signal.empty() && scan.has_signal()) f.signal[s] = scan.signal[k];
      if (!f.near_ir.empty() && scan.has_near_ir()) f.near_ir[s] = scan.near_ir[k];
      if (!f.reflectivity.empty() && scan.has_reflectivity())
        f.reflectivity[s] = static_cast<uint8_t>(std::min<uint16_t>(scan.reflectivity[k], 255));
    }
  const bool legacy = sensor.udp_profile == UdpProfile::Legacy;
  for (int m = 0; m < W; ++m) {
    f.timestamp_ns[m] = static_cast<uint64_t>(std::max<int64_t>(0, scan.column_timestamp_ns[static_cast<std::size_t>(m)]));
    f.measurement_id[m] = static_cast<uint16_t>(m);
    f.status[m] = scan.column_valid[static_cast<std::size_t>(m)] ? (legacy ? 0xFFFFFFFFu : 1u) : 0u;
    f.encoder_count[m] = legacy ? static_cast<uint64_t>(m) * 90112u / static_cast<uint64_t>(W) : 0;
    f.received[m] = 1;
  }
  return f;
}

std::string sensor_metadata_json(const SensorInfo& s) {
  std::string j = "{\n";
  j += fmt::format("  \"prod_line\": \"{}\",\n  \"prod_sn\": \"{}\",\n  \"build_rev\": \"{}\",\n", s.prod_line,
                   s.prod_sn.empty() ? "0" : s.prod_sn, s.fw_rev.empty() ? "lvo-convert" : s.fw_rev);
  j += fmt::format("  \"lidar_mode\": \"{}\",\n  \"initialization_id\": {},\n", s.lidar_mode, s.initialization_id);
  j += "  \"beam_altitude_angles\": " + json_array(s.beam_altitude_angles_deg) + ",\n";
  // Metadata readers (the SDK's and ours) reject an all-zero angle array as uncalibrated; a beam
  // model has exactly zero offsets, so one entry carries 1e-12 deg (no effect at float precision).
  std::vector<double> azimuth = s.beam_azimuth_angles_deg;
  if (!azimuth.empty() && std::all_of(azimuth.begin(), azimuth.end(), [](double a) { return a == 0.0; })) azimuth[0] = 1e-12;
  j += "  \"beam_azimuth_angles\": " + json_array(azimuth) + ",\n";
  j += fmt::format("  \"lidar_origin_to_beam_origin_mm\": {},\n", s.lidar_origin_to_beam_origin_mm);
  j += "  \"beam_to_lidar_transform\": " + json_array(s.beam_to_lidar_transform) + ",\n";
  j += "  \"lidar_to_sensor_transform\": " + json_array(s.lidar_to_sensor_transform) + ",\n";
  j += "  \"imu_to_sensor_transform\": " + json_array(s.imu_to_sensor_transform) + ",\n";
  j += fmt::format(
      "  \"data_format\": {{\n    \"pixels_per_column\": {},\n    \"columns_per_packet\": {},\n    \"columns_per_frame\": {},\n"
      "    \"pixel_shift_by_row\": {},\n    \"column_window\": [{}, {}],\n    \"udp_profile_lidar\": \"{}\",\n"
      "    \"udp_profile_imu\": \"LEGACY\"\n  }},\n",
      s.pixels_per_column, s.columns_per_packet, s.columns_per_frame, json_array(s.pixel_shift_by_row), s.column_window[0],
      s.column_window[1], to_string(s.udp_profile));
  j += fmt::format("  \"udp_port_lidar\": {},\n  \"udp_port_imu\": {}\n}}\n", s.udp_port_lidar, s.udp_port_imu);
  return j;
}

}  // namespace lvo::sources
