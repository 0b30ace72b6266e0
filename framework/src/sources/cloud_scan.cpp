#include "lvo/sources/cloud_scan.hpp"

#include <algorithm>
#include <cmath>

#include <spdlog/spdlog.h>

#include "lvo/errors.hpp"

namespace lvo::sources {

namespace {

const uint8_t* point_ptr(const rosbag::PointCloud2& c, std::size_t index) {
  return c.data.data() + (index / c.width) * c.row_step + (index % c.width) * c.point_step;
}

std::string field_list(const rosbag::PointCloud2& c) {
  std::string s;
  for (const auto& f : c.fields) s += (s.empty() ? "" : ", ") + f.name;
  return s.empty() ? "none" : s;
}

uint16_t to_u16(double v) { return !(v > 0) ? 0 : v >= 65535.0 ? 65535 : static_cast<uint16_t>(std::lround(v)); }

/// Per-point time -> ns since the scan stamp. Integer fields are ns (ouster-ros `t`, u32; values
/// above 2^31 are negative offsets that wrapped). Float fields are seconds (LIO-SAM `time`) when
/// small, else ns (ouster_example v1.10 `t`).
struct TimeScale {
  bool is_float = false;
  double float_scale = 1.0;
  int64_t ns(double raw) const {
    if (is_float) return std::llround(raw * float_scale);
    if (raw >= 2147483648.0) raw -= 4294967296.0;
    return std::llround(raw);
  }
};

}  // namespace

CloudScanDecoder::CloudScanDecoder(std::shared_ptr<const SensorInfo> sensor, StaggerMode stagger, std::string source_name)
    : sensor_(std::move(sensor)), stagger_(stagger), name_(std::move(source_name)) {}

bool CloudScanDecoder::check_range_field(const rosbag::PointCloud2& cloud, const OusterCloudFields& f) const {
  uint64_t agree = 0, total = 0;
  const std::size_t n = static_cast<std::size_t>(cloud.height) * cloud.width;
  for (std::size_t i = 0; i < n; i += 7) {
    const uint8_t* p = point_ptr(cloud, i);
    const double x = f.x.get(p), y = f.y.get(p), z = f.z.get(p);
    const double norm = std::sqrt(x * x + y * y + z * z);
    if (!std::isfinite(norm) || norm < 0.3) continue;
    ++total;
    // range is from the lidar origin, |xyz| from the cloud's frame: they differ by centimetres.
    if (std::abs(f.range.get(p) * 1e-3 - norm) <= 0.1 + 0.05 * norm) ++agree;
  }
  return total == 0 || agree * 2 >= total;
}

void CloudScanDecoder::init_layout(const rosbag::PointCloud2& cloud) {
  const OusterCloudFields f(cloud);
  if (!f.x.present || !f.y.present || !f.z.present)
    throw InputError(name_ + ": PointCloud2 without x, y, z fields (it has: " + field_list(cloud) + ")");
  // The first ouster_example driver (2018) published height 1 with every point of the scan,
  // appended column by column: organized by the metadata's H x W.
  const bool flat_full_scan = cloud.height == 1 && sensor_ &&
                              static_cast<uint64_t>(cloud.width) ==
                                  static_cast<uint64_t>(sensor_->pixels_per_column) * sensor_->columns_per_frame;
  if (cloud.height < 2 && !flat_full_scan)
    throw InputError(name_ + ": PointCloud2 is unorganized (height " + std::to_string(cloud.height) + ", width " +
                     std::to_string(cloud.width) +
                     "); lidarvo needs the driver's organized H x W cloud (ouster-ros 'organized' = true), or a "
                     "full-scan cloud of H*W points with the metadata JSON (-m)");
  CloudLayout l;
  l.height = flat_full_scan ? sensor_->pixels_per_column : static_cast<int>(cloud.height);
  l.width = flat_full_scan ? sensor_->columns_per_frame : static_cast<int>(cloud.width);
  l.column_major = flat_full_scan || detect_column_major(cloud, f);
  cloud_height_ = cloud.height;
  cloud_width_ = cloud.width;
  std::string why = "forced by --staggered";
  if (flat_full_scan && stagger_ == StaggerMode::Auto)
    l.staggered = (why = "full-scan height-1 clouds are column-major and staggered", true);
  else if (stagger_ == StaggerMode::Auto)
    l.staggered = l.column_major ? (why = "column-major clouds are always staggered", true) : detect_staggered(cloud, f, false, why);
  else
    l.staggered = stagger_ == StaggerMode::Staggered;

  if (sensor_ && (sensor_->pixels_per_column != l.height || sensor_->columns_per_frame != l.width)) {
    spdlog::warn("{}: the metadata describes {}x{} scans but the clouds are {}x{}; ignoring the metadata", name_,
                 sensor_->pixels_per_column, sensor_->columns_per_frame, l.height, l.width);
    sensor_.reset();
  }
  if (sensor_) {
    l.shifts = sensor_->pixel_shift_by_row;
  } else {
    l.shifts.assign(static_cast<std::size_t>(l.height), 0);
    l.shifts = estimate_shifts(cloud, f, l);
    double fps = 10.0;
    if (f.t.present && !f.t.is_float() && l.staggered) {
      double max_t = 0.0;
      for (int m = 0; m < l.width; ++m) max_t = std::max(max_t, f.t.get(point_ptr(cloud, l.point_index(0, (m + l.shifts[0]) % l.width))));
      const double period_s = max_t * 1e-9 * l.width / std::max(1, l.width - 1);
      if (period_s > 0.01 && period_s < 1.0) fps = 1.0 / period_s;
    }
    sensor_ = std::make_shared<const SensorInfo>(synthesize_sensor(cloud, f, l, fps, name_));
    spdlog::warn("{}: no metadata JSON (give it with -m): beam angles and destagger shifts estimated from the points", name_);
  }
  range_trusted_ = f.range.present && check_range_field(cloud, f);
  if (f.range.present && !range_trusted_)
    spdlog::warn("{}: the cloud's 'range' field disagrees with |xyz| (a known driver bug filled it with reflectivity); "
                 "using |xyz| as range",
                 name_);
  has_signal_ = f.signal.present && profile_has_signal(sensor_->udp_profile);
  spdlog::info("{}: PointCloud2 {}x{}, fields [{}], {} order, {} ({}), range from {}", name_, l.height, l.width,
               field_list(cloud), l.column_major ? "column-major" : "row-major", l.staggered ? "staggered" : "destaggered",
               why, range_trusted_ ? "the range field" : "|xyz|");
  layout_ = std::move(l);
}

LidarScan CloudScanDecoder::decode(const rosbag::PointCloud2& cloud, uint64_t scan_index) {
  if (!layout_) init_layout(cloud);
  const CloudLayout& l = *layout_;
  if (cloud.height != cloud_height_ || cloud.width != cloud_width_)
    throw InputError(name_ + ": cloud " + std::to_string(scan_index) + " is " + std::to_string(cloud.height) + "x" +
                     std::to_string(cloud.width) + ", the stream started with " + std::to_string(cloud_height_) + "x" +
                     std::to_string(cloud_width_));
  const OusterCloudFields f(cloud);
  if (!f.x.present || !f.y.present || !f.z.present)
    throw InputError(name_ + ": cloud " + std::to_string(scan_index) + " has no x, y, z fields");
  const int H = l.height, W = l.width;
  const auto n = static_cast<std::size_t>(H) * W;

  TimeScale ts_scale;
  if (f.t.present && f.t.is_float()) {
    ts_scale.is_float = true;
    double max_abs = 0.0;
    for (std::size_t i = 0; i < n; i += 97) max_abs = std::max(max_abs, std::abs(f.t.get(point_ptr(cloud, i))));
    ts_scale.float_scale = max_abs < 10.0 ? 1e9 : 1.0;
  }

  LidarScan s;
  s.height = H;
  s.width = W;
  s.scan_index = scan_index;
  s.frame_id = cloud.seq;
  s.sensor = sensor_;
  s.range_m.assign(n, 0.0f);
  s.xyz_m.assign(n * 3, 0.0f);
  s.valid.assign(n, 0);
  if (has_signal_) s.signal.assign(n, 0);
  if (f.near_ir.present) s.near_ir.assign(n, 0);
  if (f.reflectivity.present) s.reflectivity.assign(n, 0);
  s.column_timestamp_ns.assign(static_cast<std::size_t>(W), 0);
  s.column_valid.assign(static_cast<std::size_t>(W), 0);
  std::vector<uint8_t> have_ts(static_cast<std::size_t>(W), 0);
  const int64_t stamp_ns = static_cast<int64_t>(cloud.stamp.ns());

  for (int u = 0; u < H; ++u) {
    for (int v = 0; v < W; ++v) {
      const std::size_t k = static_cast<std::size_t>(u) * W + v;
      const int m = l.firing_column(u, v);
      const uint8_t* p = point_ptr(cloud, l.point_index(u, v));
      if (f.t.present && !have_ts[m]) {
        s.column_timestamp_ns[m] = stamp_ns + ts_scale.ns(f.t.get(p));
        have_ts[m] = 1;
      }
      const double x = f.x.get(p), y = f.y.get(p), z = f.z.get(p);
      const bool finite = std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
      const double range = range_trusted_ ? f.range.get(p) * 1e-3 : finite ? std::sqrt(x * x + y * y + z * z) : 0.0;
      if (has_signal_) s.signal[k] = to_u16(f.signal.get(p));
      if (f.near_ir.present) s.near_ir[k] = to_u16(f.near_ir.get(p));
      if (f.reflectivity.present) s.reflectivity[k] = to_u16(f.reflectivity.get(p));
      if (!finite || (x == 0.0 && y == 0.0 && z == 0.0) || !(range > 0.0)) continue;
      s.valid[k] = 1;
      s.column_valid[m] = 1;
      s.range_m[k] = static_cast<float>(range);
      s.xyz_m[3 * k] = static_cast<float>(x);
      s.xyz_m[3 * k + 1] = static_cast<float>(y);
      s.xyz_m[3 * k + 2] = static_cast<float>(z);
    }
  }
  if (!f.t.present) {
    const double spacing_ns = 1e9 / (sensor_->frame_rate_hz * W);
    for (int m = 0; m < W; ++m) s.column_timestamp_ns[m] = stamp_ns + std::llround(m * spacing_ns);
  }
  return s;
}

}  // namespace lvo::sources
