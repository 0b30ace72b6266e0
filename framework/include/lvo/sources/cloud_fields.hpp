#pragma once
// Named point fields of a PointCloud2, resolved by name with the offset and datatype the message
// declares (never assumed: Ouster drivers changed widths and order between versions, FORMATS.md 2).
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <string_view>

#include "lvo/rosbag/ros_messages.hpp"

namespace lvo::sources {

/// Reads one field of any PointField datatype as double (honouring is_bigendian).
struct FieldReader {
  bool present = false;
  uint32_t offset = 0;
  uint8_t datatype = 0;
  bool big_endian = false;
  bool is_float() const { return datatype == rosbag::PointField::Float32 || datatype == rosbag::PointField::Float64; }

  /// The first of `names` the cloud declares (count >= 1), or an absent reader.
  static FieldReader find(const rosbag::PointCloud2& cloud, std::initializer_list<std::string_view> names) {
    for (auto name : names)
      if (const auto* f = cloud.field(name)) return FieldReader{true, f->offset, f->datatype, cloud.is_bigendian};
    return {};
  }

  double get(const uint8_t* point) const {
    uint8_t b[8] = {};
    const std::size_t n = rosbag::datatype_size(datatype);
    std::memcpy(b, point + offset, n);
    if (big_endian)
      for (std::size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    switch (datatype) {
      case rosbag::PointField::Int8: return static_cast<int8_t>(b[0]);
      case rosbag::PointField::Uint8: return b[0];
      case rosbag::PointField::Int16: return as<int16_t>(b);
      case rosbag::PointField::Uint16: return as<uint16_t>(b);
      case rosbag::PointField::Int32: return as<int32_t>(b);
      case rosbag::PointField::Uint32: return as<uint32_t>(b);
      case rosbag::PointField::Float32: return as<float>(b);
      case rosbag::PointField::Float64: return as<double>(b);
      default: return 0.0;
    }
  }

 private:
  template <typename T>
  static T as(const uint8_t* b) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return v;
  }
};

/// The fields lidarvo uses, under every name the Ouster drivers (and LIO-SAM style clouds) used.
struct OusterCloudFields {
  FieldReader x, y, z, signal, reflectivity, near_ir, range, ring, t;
  explicit OusterCloudFields(const rosbag::PointCloud2& cloud)
      : x(FieldReader::find(cloud, {"x"})),
        y(FieldReader::find(cloud, {"y"})),
        z(FieldReader::find(cloud, {"z"})),
        signal(FieldReader::find(cloud, {"signal", "intensity"})),
        reflectivity(FieldReader::find(cloud, {"reflectivity"})),
        near_ir(FieldReader::find(cloud, {"near_ir", "ambient", "noise"})),
        range(FieldReader::find(cloud, {"range"})),
        ring(FieldReader::find(cloud, {"ring"})),
        t(FieldReader::find(cloud, {"t", "time", "timestamp"})) {}
};

}  // namespace lvo::sources
