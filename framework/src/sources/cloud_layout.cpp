#include "lvo/sources/cloud_layout.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace lvo::sources {

namespace {

constexpr double kTwoPi = 2.0 * M_PI;

struct PointAccess {
  const rosbag::PointCloud2& cloud;
  const uint8_t* at(std::size_t index) const {
    const std::size_t row = index / cloud.width, col = index % cloud.width;
    return cloud.data.data() + row * cloud.row_step + col * cloud.point_step;
  }
};

bool valid_xyz(double x, double y, double z) {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && (x != 0.0 || y != 0.0 || z != 0.0);
}

/// Column position of a point's azimuth in a destaggered image: column 0 looks along lidar +X
/// (= sensor -X, behind), azimuth decreasing with column (FORMATS.md 2.3 / 3.4).
double azimuth_column(double x, double y, int width) {
  const double az_lidar = std::atan2(y, x) + M_PI;  // sensor frame -> lidar frame (180 deg about Z)
  double c = (1.0 - az_lidar / kTwoPi) * width;
  c = std::fmod(c, static_cast<double>(width));
  return c < 0 ? c + width : c;
}

double wrap_half(double d, int width) {
  d = std::fmod(d, static_cast<double>(width));
  if (d > width / 2.0) d -= width;
  if (d <= -width / 2.0) d += width;
  return d;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

bool detect_column_major(const rosbag::PointCloud2& cloud, const OusterCloudFields& f) {
  if (!f.ring.present || cloud.height < 2 || static_cast<uint64_t>(cloud.height) * cloud.width < 2) return false;
  const PointAccess p{cloud};
  return std::lround(f.ring.get(p.at(1))) == 1;
}

bool detect_staggered(const rosbag::PointCloud2& cloud, const OusterCloudFields& f, bool column_major, std::string& why) {
  const int H = static_cast<int>(cloud.height), W = static_cast<int>(cloud.width);
  const PointAccess p{cloud};
  std::vector<double> spreads;
  for (int v = 0; v < W; v += std::max(1, W / 64)) {
    std::vector<double> cols;
    for (int u = 0; u < H; ++u) {
      const std::size_t idx = column_major ? static_cast<std::size_t>(v) * H + u : static_cast<std::size_t>(u) * W + v;
      const uint8_t* pt = p.at(idx);
      const double x = f.x.get(pt), y = f.y.get(pt), z = f.z.get(pt);
      if (!valid_xyz(x, y, z) || std::hypot(x, y) < 0.5) continue;  // near points: beam offsets dominate
      cols.push_back(azimuth_column(x, y, W));
    }
    if (cols.size() < 4) continue;
    const double ref = cols.front();
    std::vector<double> dev;
    for (double c : cols) dev.push_back(wrap_half(c - ref, W));
    const double m = median(dev);
    std::vector<double> absdev;
    for (double d : dev) absdev.push_back(std::abs(d - m));
    spreads.push_back(median(absdev));
  }
  if (spreads.empty()) {
    why = "no valid points to measure the in-column azimuth spread; assuming staggered";
    return true;
  }
  const double spread = median(spreads);
  const bool staggered = spread >= 1.5;
  why = fmt::format("median in-column azimuth spread {:.2f} columns over {} columns -> {}", spread, spreads.size(),
                    staggered ? "staggered" : "destaggered");
  return staggered;
}

std::vector<int> estimate_shifts(const rosbag::PointCloud2& cloud, const OusterCloudFields& f, const CloudLayout& layout) {
  const int H = layout.height, W = layout.width;
  std::vector<int> shifts(static_cast<std::size_t>(H), 0);
  const PointAccess p{cloud};
  std::vector<double> offsets(static_cast<std::size_t>(H), 0.0);
  std::vector<bool> known(static_cast<std::size_t>(H), false);
  double column_ns = 0.0;
  if (!layout.staggered && f.t.present) {
    double max_t = 0.0;
    for (std::size_t i = 0; i < static_cast<std::size_t>(H) * W; ++i) max_t = std::max(max_t, f.t.get(p.at(i)));
    column_ns = max_t > 0 ? max_t / (W - 1) : 0.0;
  }
  for (int u = 0; u < H; ++u) {
    std::vector<double> d;
    for (int c = 0; c < W; ++c) {
      // Pixel (u, c) of the cloud as stored: staggered -> column c fired at c; destaggered -> at t.
      const std::size_t idx = layout.column_major ? static_cast<std::size_t>(c) * H + u : static_cast<std::size_t>(u) * W + c;
      const uint8_t* pt = p.at(idx);
      if (layout.staggered) {
        const double x = f.x.get(pt), y = f.y.get(pt), z = f.z.get(pt);
        if (!valid_xyz(x, y, z) || std::hypot(x, y) < 0.5) continue;
        d.push_back(wrap_half(azimuth_column(x, y, W) - c, W));
      } else if (column_ns > 0) {
        d.push_back(wrap_half(c - f.t.get(pt) / column_ns, W));
      }
    }
    if (d.size() >= 8) {
      offsets[u] = median(d);
      known[u] = true;
    }
  }
  std::vector<double> all;
  for (int u = 0; u < H; ++u)
    if (known[u]) all.push_back(offsets[u]);
  if (all.empty()) return shifts;
  // Firing times give the shifts themselves; azimuths only up to a global column offset, which is
  // chosen so the shifts centre on 0 (the convention of recent firmware).
  const double centre = layout.staggered ? std::round(median(all)) : 0.0;
  for (int u = 0; u < H; ++u) shifts[u] = known[u] ? static_cast<int>(std::lround(offsets[u] - centre)) : 0;
  return shifts;
}

SensorInfo synthesize_sensor(const rosbag::PointCloud2& cloud, const OusterCloudFields& f, const CloudLayout& layout,
                             double frame_rate_hz, const std::string& source_name) {
  SensorInfo s;
  const int H = layout.height, W = layout.width;
  s.source_path = source_name + " (no metadata: geometry measured from the points)";
  s.prod_line = "unknown (PointCloud2)";
  s.pixels_per_column = H;
  s.columns_per_frame = W;
  s.columns_per_packet = 16;
  s.frame_rate_hz = frame_rate_hz;
  s.lidar_mode = fmt::format("{}x{}", W, static_cast<int>(std::lround(frame_rate_hz)));
  s.column_window = {0, W - 1};
  s.pixel_shift_by_row = layout.shifts;
  s.beam_altitude_angles_deg.assign(static_cast<std::size_t>(H), 0.0);
  s.beam_azimuth_angles_deg.assign(static_cast<std::size_t>(H), 0.0);
  const PointAccess p{cloud};
  for (int u = 0; u < H; ++u) {
    std::vector<double> elev, az;
    for (int v = 0; v < W; v += 4) {
      const uint8_t* pt = p.at(layout.point_index(u, v));
      const double x = f.x.get(pt), y = f.y.get(pt), z = f.z.get(pt);
      if (!valid_xyz(x, y, z) || std::hypot(x, y) < 0.5) continue;
      elev.push_back(std::atan2(z, std::hypot(x, y)) * 180.0 / M_PI);
      az.push_back(wrap_half(azimuth_column(x, y, W) - layout.firing_column(u, v), W) * 360.0 / W);
    }
    s.beam_altitude_angles_deg[u] = elev.empty() ? 0.0 : median(elev);
    s.beam_azimuth_angles_deg[u] = az.empty() ? 0.0 : median(az);
  }
  const std::array<double, 16> identity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  s.beam_to_lidar_transform = identity;
  // The points are in their own frame; the 180 deg turn about Z keeps column 0 behind it (os_sensor
  // convention) so a LUT built from this sensor reproduces the points' azimuths. No offsets known.
  s.lidar_to_sensor_transform = {-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  s.imu_to_sensor_transform = identity;
  const bool sig = f.signal.present, nir = f.near_ir.present;
  s.udp_profile = sig ? (nir ? UdpProfile::Rng19Rfl8Sig16Nir16 : UdpProfile::Legacy) : UdpProfile::Rng15Rfl8Nir8;
  return s;
}

}  // namespace lvo::sources
