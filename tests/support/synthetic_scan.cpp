#include "support/synthetic_scan.hpp"

#include <cmath>
#include <limits>
#include <memory>

#include <Eigen/Geometry>

namespace lvo::test {

namespace {

constexpr double kRoomMin[3] = {-12.0, -8.0, -2.0};
constexpr double kRoomMax[3] = {12.0, 8.0, 4.0};

/// Distance along a ray from inside the box to the wall it exits through.
double exit_distance(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) continue;
    const double wall = d[a] > 0 ? kRoomMax[a] : kRoomMin[a];
    t = std::min(t, (wall - o[a]) / d[a]);
  }
  return t;
}

/// Smooth blobs plus a checkerboard: corners for detectors, gradients for KLT.
double texture(const Eigen::Vector3d& p) {
  const double checker = (static_cast<int>(std::floor(p.x() * 1.3) + std::floor(p.y() * 1.3) + std::floor(p.z() * 1.7)) & 1) ? 1.0 : 0.0;
  const double blobs = 0.5 + 0.25 * std::sin(2.1 * p.x() + 0.7 * p.z()) * std::cos(1.7 * p.y() - 1.1 * p.z()) +
                       0.25 * std::sin(5.3 * p.x() * p.y() * 0.1 + 3.0 * p.z());
  return 0.55 * checker + 0.45 * blobs;
}

}  // namespace

LidarScan make_room_scan(const SyntheticScanOptions& opt) {
  LidarScan scan;
  scan.height = opt.height;
  scan.width = opt.width;
  auto sensor = std::make_shared<SensorInfo>();
  sensor->prod_line = "SYNTHETIC";
  sensor->pixels_per_column = opt.height;
  sensor->columns_per_frame = opt.width;
  sensor->column_window = {0, opt.width - 1};
  sensor->pixel_shift_by_row.assign(opt.height, 0);
  sensor->udp_profile = UdpProfile::Rng19Rfl8Sig16Nir16;
  scan.sensor = sensor;
  scan.scan_index = opt.scan_index;
  const size_t n = static_cast<size_t>(opt.height) * opt.width;
  scan.range_m.assign(n, 0.f);
  scan.xyz_m.assign(3 * n, 0.f);
  scan.valid.assign(n, 0);
  if (opt.with_signal) scan.signal.assign(n, 0);
  if (opt.with_near_ir) scan.near_ir.assign(n, 0);
  if (opt.with_reflectivity) scan.reflectivity.assign(n, 0);
  const Eigen::Matrix3d R = opt.T_room_sensor.topLeftCorner<3, 3>();
  const Eigen::Vector3d origin = opt.T_room_sensor.topRightCorner<3, 1>();
  for (int v = 0; v < opt.width; ++v) {
    const double azimuth = 2.0 * M_PI * (1.0 - (v + 0.5) / opt.width);
    for (int u = 0; u < opt.height; ++u) {
      const double elevation = (0.5 - (u + 0.5) / opt.height) * opt.vertical_fov_deg * M_PI / 180.0;
      const Eigen::Vector3d d_sensor(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                                     std::sin(elevation));
      const Eigen::Vector3d d_room = R * d_sensor;
      const double t = exit_distance(origin, d_room);
      const size_t i = static_cast<size_t>(u) * opt.width + v;
      if (!std::isfinite(t) || t < 0.3) continue;
      const Eigen::Vector3d hit = origin + t * d_room;
      const Eigen::Vector3d p = t * d_sensor;
      scan.range_m[i] = static_cast<float>(t);
      for (int a = 0; a < 3; ++a) scan.xyz_m[3 * i + a] = static_cast<float>(p[a]);
      scan.valid[i] = 1;
      const double tex = texture(hit);
      if (opt.with_signal) scan.signal[i] = static_cast<uint16_t>(50 + 900 * tex);
      if (opt.with_near_ir) scan.near_ir[i] = static_cast<uint16_t>(200 + 600 * texture(hit * 0.5 + Eigen::Vector3d(3, 1, 0)));
      if (opt.with_reflectivity) scan.reflectivity[i] = static_cast<uint16_t>(10 + 200 * tex);
    }
  }
  const int64_t column_ns = 100'000'000 / opt.width;  // 10 Hz
  for (int m = 0; m < opt.width; ++m) scan.column_timestamp_ns.push_back(opt.start_time_ns + m * column_ns);
  scan.column_valid.assign(opt.width, 1);
  return scan;
}

LidarScan shift_columns(const LidarScan& in, int k) {
  LidarScan out = in;
  const int W = in.width, H = in.height;
  const double yaw = -2.0 * M_PI * k / W;
  const Eigen::Matrix3f Rz = Eigen::AngleAxisf(static_cast<float>(yaw), Eigen::Vector3f::UnitZ()).toRotationMatrix();
  for (int u = 0; u < H; ++u) {
    for (int v = 0; v < W; ++v) {
      const int src = ((v - k) % W + W) % W;
      const size_t i = static_cast<size_t>(u) * W + v, j = static_cast<size_t>(u) * W + src;
      out.range_m[i] = in.range_m[j];
      out.valid[i] = in.valid[j];
      if (in.has_signal()) out.signal[i] = in.signal[j];
      if (in.has_near_ir()) out.near_ir[i] = in.near_ir[j];
      if (in.has_reflectivity()) out.reflectivity[i] = in.reflectivity[j];
      const Eigen::Vector3f p = Rz * Eigen::Vector3f(in.xyz_m[3 * j], in.xyz_m[3 * j + 1], in.xyz_m[3 * j + 2]);
      for (int a = 0; a < 3; ++a) out.xyz_m[3 * i + a] = p[a];
    }
  }
  return out;
}

}  // namespace lvo::test
