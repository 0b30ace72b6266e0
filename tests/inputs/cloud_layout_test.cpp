// PointCloud2 -> LidarScan over the Ouster driver layouts (FORMATS.md 2): clouds built from real
// OS-1-128 scans in each layout decode back to the same scan; fields are found by name at the
// declared offsets/types; staggering and column-major order are detected; without metadata the
// shifts are measured; a range field holding reflectivity (2020-12 driver bug) is replaced by |xyz|.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "inputs/input_test_util.hpp"
#include "lvo/ouster/destagger.hpp"
#include "lvo/ouster/metadata_json.hpp"
#include "lvo/rosbag/ros_messages.hpp"
#include "lvo/sources/cloud_scan.hpp"
#include "lvo/sources/scan_export.hpp"
#include "support/test_data.hpp"

using namespace lvo;
using rosbag::PointField;

namespace {

enum class Order { Destaggered, Staggered, ColumnMajor };

struct Layout {
  std::vector<PointField> fields;
  uint32_t step = 48;
  Order order = Order::Destaggered;
  bool nan_invalid = false;           ///< ouster-ros >= 0.13: NaN xyz for no return
  bool range_is_reflectivity = false; ///< ouster_example 20201209 bug
};

void put_value(uint8_t* p, uint8_t type, double v) {
  auto put = [&](auto x) { std::memcpy(p, &x, sizeof x); };
  switch (type) {
    case PointField::Int8: put(static_cast<int8_t>(v)); break;
    case PointField::Uint8: put(static_cast<uint8_t>(std::min(v, 255.0))); break;
    case PointField::Int16: put(static_cast<int16_t>(v)); break;
    case PointField::Uint16: put(static_cast<uint16_t>(v)); break;
    case PointField::Int32: put(static_cast<int32_t>(v)); break;
    case PointField::Uint32: put(static_cast<uint32_t>(v)); break;
    case PointField::Float32: put(static_cast<float>(v)); break;
    case PointField::Float64: put(v); break;
  }
}

/// A cloud of `scan` in `layout`, values by field name as the drivers fill them.
rosbag::PointCloud2 cloud_of(const LidarScan& scan, const Layout& l) {
  rosbag::PointCloud2 c;
  const int H = scan.height, W = scan.width;
  c.height = static_cast<uint32_t>(H);
  c.width = static_cast<uint32_t>(W);
  c.fields = l.fields;
  c.point_step = l.step;
  c.row_step = l.step * c.width;
  c.data.assign(static_cast<std::size_t>(c.row_step) * H, 0);
  c.stamp = rosbag::RosTime::from_ns(static_cast<uint64_t>(scan.timestamp_ns()));
  const auto& shifts = scan.sensor->pixel_shift_by_row;
  for (int u = 0; u < H; ++u)
    for (int v = 0; v < W; ++v) {
      const std::size_t k = static_cast<std::size_t>(u) * W + v;
      const int m = ouster::destaggered_column(v, -shifts[u], W);
      const std::size_t idx = l.order == Order::Destaggered ? k
                              : l.order == Order::Staggered ? static_cast<std::size_t>(u) * W + m
                                                            : static_cast<std::size_t>(m) * H + u;
      uint8_t* p = c.data.data() + idx * l.step;
      const bool ok = scan.valid[k];
      const double nan = std::nan("");
      for (const auto& f : l.fields) {
        double v_out = 0;
        const double dt_ns = static_cast<double>(scan.column_timestamp_ns[m] - scan.timestamp_ns());
        if (f.name == "x" || f.name == "y" || f.name == "z") {
          const int axis = f.name[0] - 'x';
          v_out = ok ? scan.xyz_m[3 * k + axis] : l.nan_invalid ? nan : 0.0;
        } else if (f.name == "intensity" || f.name == "signal") v_out = scan.has_signal() ? scan.signal[k] : 0;
        else if (f.name == "reflectivity") v_out = scan.reflectivity[k];
        else if (f.name == "ambient" || f.name == "noise" || f.name == "near_ir") v_out = scan.near_ir[k];
        else if (f.name == "ring") v_out = u;
        else if (f.name == "t") v_out = dt_ns;
        else if (f.name == "time") v_out = dt_ns * 1e-9;
        else if (f.name == "range") v_out = l.range_is_reflectivity ? scan.reflectivity[k] : ok ? std::round(scan.range_m[k] * 1000.0) : 0;
        put_value(p + f.offset, f.datatype, v_out);
      }
    }
  return c;
}

Layout original() {  // ouster_ros::Point, ring u16 (FORMATS.md 2.2)
  return {{{"x", 0, 7, 1}, {"y", 4, 7, 1}, {"z", 8, 7, 1}, {"intensity", 16, 7, 1}, {"t", 20, 6, 1},
           {"reflectivity", 24, 4, 1}, {"ring", 26, 4, 1}, {"ambient", 28, 4, 1}, {"range", 32, 6, 1}},
          48};
}

class CloudLayouts : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto data = test::ouster_data_dir();
    if (!data) GTEST_SKIP() << test::ouster_data_missing_message();
    const auto s = test::lb_n3(*data);
    SourceOptions o;
    o.metadata_path = s.json.string();
    scans_ = test::read_all_scans(s.pcap.string(), o);
    ASSERT_EQ(scans_.size(), 3u);
    sensor_ = scans_[0].sensor;
  }
  /// Encodes and decodes through the ROS serialization too.
  LidarScan decode(const rosbag::PointCloud2& c, std::shared_ptr<const SensorInfo> sensor, sources::StaggerMode mode,
                   sources::CloudScanDecoder* keep = nullptr) {
    const std::string bytes = rosbag::encode_point_cloud2(c);
    const auto back = rosbag::decode_point_cloud2(std::span(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()), "t");
    sources::CloudScanDecoder local(std::move(sensor), mode, "test");
    sources::CloudScanDecoder& d = keep ? *keep : local;
    return d.decode(back, 0);
  }
  std::vector<LidarScan> scans_;
  std::shared_ptr<const SensorInfo> sensor_;
};

}  // namespace

TEST_F(CloudLayouts, OusterRosCloudWithMetadataIsBitIdentical) {
  for (const auto& s : scans_) test::expect_same_scan(s, decode(sources::make_ouster_cloud(s), sensor_, sources::StaggerMode::Auto));
}

TEST_F(CloudLayouts, StaggeredRowMajorIsDetectedAndDestaggered) {
  Layout l = original();
  l.order = Order::Staggered;
  sources::CloudScanDecoder d(sensor_, sources::StaggerMode::Auto, "test");
  test::expect_same_scan(scans_[1], decode(cloud_of(scans_[1], l), sensor_, sources::StaggerMode::Auto, &d));
  EXPECT_TRUE(d.layout()->staggered);
  EXPECT_FALSE(d.layout()->column_major);
}

TEST_F(CloudLayouts, ColumnMajorFirmware1xOrderIsDetected) {
  Layout l = original();
  l.fields[6].datatype = PointField::Uint8;  // ring u8 in the v1.x drivers
  l.order = Order::ColumnMajor;
  sources::CloudScanDecoder d(sensor_, sources::StaggerMode::Auto, "test");
  test::expect_same_scan(scans_[0], decode(cloud_of(scans_[0], l), sensor_, sources::StaggerMode::Auto, &d));
  EXPECT_TRUE(d.layout()->column_major);
}

TEST_F(CloudLayouts, FlatFullScanOfTheFirstDriverIsReadColumnMajor) {
  // ouster_example 2018: height 1, every point of the scan appended column by column.
  Layout l = original();
  l.order = Order::ColumnMajor;
  rosbag::PointCloud2 c = cloud_of(scans_[2], l);
  c.width *= c.height;
  c.height = 1;
  c.row_step = c.width * c.point_step;
  test::expect_same_scan(scans_[2], decode(c, sensor_, sources::StaggerMode::Auto));
  EXPECT_THROW(decode(c, nullptr, sources::StaggerMode::Auto), InputError) << "needs the metadata's H x W";
}

TEST_F(CloudLayouts, ForcingTheWrongStaggeringChangesTheImage) {
  const auto c = sources::make_ouster_cloud(scans_[0]);
  const LidarScan wrong = decode(c, sensor_, sources::StaggerMode::Staggered);
  EXPECT_NE(wrong.range_m, scans_[0].range_m);
}

TEST_F(CloudLayouts, FieldsAreFoundByNameAtDeclaredOffsetsAndTypes) {
  // Shan et al.'s PointOuster: intensity F32 @16, time F32 seconds @20, noise U8 @24, ring U16 @26, step 32.
  Layout l{{{"x", 0, 7, 1}, {"y", 4, 7, 1}, {"z", 8, 7, 1}, {"intensity", 16, 7, 1}, {"time", 20, 7, 1},
            {"noise", 24, 2, 1}, {"ring", 26, 4, 1}},
           32};
  const LidarScan& e = scans_[2];
  const LidarScan a = decode(cloud_of(e, l), sensor_, sources::StaggerMode::Auto);
  EXPECT_EQ(a.signal, e.signal);
  EXPECT_EQ(a.valid, e.valid);
  EXPECT_FALSE(a.has_reflectivity());
  for (std::size_t k = 0; k < e.near_ir.size(); ++k) ASSERT_EQ(a.near_ir[k], std::min<uint16_t>(e.near_ir[k], 255)) << k;
  // No range field: |xyz|, which differs from the lidar-origin range by the beam offsets only.
  for (std::size_t k = 0; k < e.range_m.size(); ++k)
    if (e.valid[k]) {
      ASSERT_NEAR(a.range_m[k], e.range_m[k], 0.08) << k;
    }
  for (int m = 0; m < e.width; ++m) ASSERT_NEAR(a.column_timestamp_ns[m], e.column_timestamp_ns[m], 1000.0) << m;
}

TEST_F(CloudLayouts, NanPointsAreNoReturn) {
  Layout l = original();
  l.nan_invalid = true;
  test::expect_same_scan(scans_[0], decode(cloud_of(scans_[0], l), sensor_, sources::StaggerMode::Auto));
}

TEST_F(CloudLayouts, RangeHoldingReflectivityIsReplacedByXyzNorm) {
  Layout l = original();
  l.range_is_reflectivity = true;
  sources::CloudScanDecoder d(sensor_, sources::StaggerMode::Auto, "test");
  const LidarScan a = decode(cloud_of(scans_[0], l), sensor_, sources::StaggerMode::Auto, &d);
  EXPECT_FALSE(d.range_field_trusted());
  for (std::size_t k = 0; k < a.range_m.size(); ++k)
    if (a.valid[k]) {
      const float* p = &a.xyz_m[3 * k];
      ASSERT_NEAR(a.range_m[k], std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]), 1e-6 * a.range_m[k]) << k;
    }
}

TEST_F(CloudLayouts, WithoutMetadataShiftsAndBeamAnglesAreMeasured) {
  for (Order order : {Order::Destaggered, Order::Staggered}) {
    Layout l = original();
    l.order = order;
    sources::CloudScanDecoder d(nullptr, sources::StaggerMode::Auto, "test");
    const LidarScan a = decode(cloud_of(scans_[0], l), nullptr, sources::StaggerMode::Auto, &d);
    ASSERT_TRUE(d.sensor());
    EXPECT_EQ(d.layout()->staggered, order == Order::Staggered);
    // Shifts are defined up to a global column offset.
    const auto& est = d.sensor()->pixel_shift_by_row;
    const auto& ref = sensor_->pixel_shift_by_row;
    for (std::size_t u = 0; u < ref.size(); ++u) ASSERT_EQ(est[u] - ref[u], est[0] - ref[0]) << "row " << u;
    // Measured altitudes near the calibration: the points' origin sits 36 mm below the lidar's and
    // this capture is indoors, so apparent elevations differ by a few tenths of a degree.
    for (std::size_t u = 0; u < ref.size(); ++u)
      EXPECT_NEAR(d.sensor()->beam_altitude_angles_deg[u], sensor_->beam_altitude_angles_deg[u], 0.6) << u;
    // From firing times the shifts are exact; from azimuths up to that constant, which rotates a
    // destaggered image (a destaggered cloud keeps its columns).
    if (order == Order::Destaggered) {
      EXPECT_EQ(est, ref);
      EXPECT_EQ(a.column_timestamp_ns, scans_[0].column_timestamp_ns);
    }
    const int c = order == Order::Staggered ? est[0] - ref[0] : 0, W = a.width;
    std::size_t same = 0, total = 0;
    for (int u = 0; u < a.height; ++u)
      for (int v = 0; v < W; ++v) {
        const std::size_t ka = static_cast<std::size_t>(u) * W + ((v + c) % W + W) % W, ke = static_cast<std::size_t>(u) * W + v;
        total += scans_[0].valid[ke];
        same += scans_[0].valid[ke] && a.range_m[ka] == scans_[0].range_m[ke];
      }
    EXPECT_EQ(same, total);
  }
}

TEST_F(CloudLayouts, UnorganizedOrSizeChangingCloudsAreClearErrors) {
  rosbag::PointCloud2 flat = sources::make_ouster_cloud(scans_[0]);
  flat.width = flat.width * flat.height - 1;  // not a whole scan
  flat.height = 1;
  flat.row_step = flat.width * flat.point_step;
  flat.data.resize(flat.row_step);
  sources::CloudScanDecoder d(sensor_, sources::StaggerMode::Auto, "test");
  EXPECT_THROW(d.decode(flat, 0), InputError);
  sources::CloudScanDecoder d2(sensor_, sources::StaggerMode::Auto, "test");
  d2.decode(sources::make_ouster_cloud(scans_[0]), 0);
  rosbag::PointCloud2 half = sources::make_ouster_cloud(scans_[1]);
  half.height /= 2;
  half.data.resize(half.data.size() / 2);
  EXPECT_THROW(d2.decode(half, 1), InputError);
  rosbag::PointCloud2 noxyz = sources::make_ouster_cloud(scans_[0]);
  noxyz.fields.erase(noxyz.fields.begin());
  sources::CloudScanDecoder d3(sensor_, sources::StaggerMode::Auto, "test");
  EXPECT_THROW(d3.decode(noxyz, 0), InputError);
}
