#include "lvo/rosbag/ros_messages.hpp"

#include "lvo/rosbag/byte_cursor.hpp"

namespace lvo::rosbag {

namespace {

// Definitions as `rosmsg show` / rosbag record store them: the message, then each dependency
// after a line of '=' and a "MSG: <type>" line. Comments are omitted (they do not enter the md5).
constexpr std::string_view kHeaderDef =
    "uint32 seq\n"
    "time stamp\n"
    "string frame_id\n";
constexpr std::string_view kPointFieldDef =
    "uint8 INT8    = 1\n"
    "uint8 UINT8   = 2\n"
    "uint8 INT16   = 3\n"
    "uint8 UINT16  = 4\n"
    "uint8 INT32   = 5\n"
    "uint8 UINT32  = 6\n"
    "uint8 FLOAT32 = 7\n"
    "uint8 FLOAT64 = 8\n"
    "\n"
    "string name\n"
    "uint32 offset\n"
    "uint8  datatype\n"
    "uint32 count\n";
const std::string& point_cloud2_definition() {
  static const std::string def = std::string(
                                     "Header header\n"
                                     "uint32 height\n"
                                     "uint32 width\n"
                                     "PointField[] fields\n"
                                     "bool    is_bigendian\n"
                                     "uint32  point_step\n"
                                     "uint32  row_step\n"
                                     "uint8[] data\n"
                                     "bool is_dense\n"
                                     "\n"
                                     "================================================================================\n"
                                     "MSG: std_msgs/Header\n") +
                                 std::string(kHeaderDef) +
                                 "\n================================================================================\n"
                                 "MSG: sensor_msgs/PointField\n" +
                                 std::string(kPointFieldDef);
  return def;
}

}  // namespace

std::string_view message_definition(std::string_view type) {
  if (type == kPointCloud2Type) return point_cloud2_definition();
  if (type == kPacketMsgType) return "uint8[] buf\n";
  if (type == kStringType) return "string data\n";
  return {};
}

std::size_t datatype_size(uint8_t datatype) {
  switch (datatype) {
    case PointField::Int8:
    case PointField::Uint8: return 1;
    case PointField::Int16:
    case PointField::Uint16: return 2;
    case PointField::Int32:
    case PointField::Uint32:
    case PointField::Float32: return 4;
    case PointField::Float64: return 8;
    default: return 0;
  }
}

const PointField* PointCloud2::field(std::string_view name) const {
  for (const auto& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

PointCloud2 decode_point_cloud2(std::span<const uint8_t> message, const std::string& where) {
  ByteCursor c(message, where);
  PointCloud2 m;
  m.seq = c.u32("header.seq");
  m.stamp.sec = c.u32("header.stamp.sec");
  m.stamp.nsec = c.u32("header.stamp.nsec");
  m.frame_id = c.string("header.frame_id");
  m.height = c.u32("height");
  m.width = c.u32("width");
  // A PointField takes at least 4 (name length) + 4 + 1 + 4 bytes.
  const uint32_t n_fields = c.count(13, "fields");
  m.fields.resize(n_fields);
  for (auto& f : m.fields) {
    f.name = c.string("fields[].name");
    f.offset = c.u32("fields[].offset");
    f.datatype = c.u8("fields[].datatype");
    f.count = c.u32("fields[].count");
  }
  m.is_bigendian = c.u8("is_bigendian") != 0;
  m.point_step = c.u32("point_step");
  m.row_step = c.u32("row_step");
  const auto data = c.length_prefixed("data");
  m.is_dense = c.u8("is_dense") != 0;

  const uint64_t expected = static_cast<uint64_t>(m.row_step) * m.height;
  if (data.size() < expected)
    c.fail("PointCloud2 data has " + std::to_string(data.size()) + " bytes, expected row_step " + std::to_string(m.row_step) +
           " x height " + std::to_string(m.height) + " = " + std::to_string(expected));
  if (static_cast<uint64_t>(m.point_step) * m.width > m.row_step)
    c.fail("PointCloud2 row_step " + std::to_string(m.row_step) + " is smaller than point_step " +
           std::to_string(m.point_step) + " x width " + std::to_string(m.width));
  for (const auto& f : m.fields) {
    const std::size_t size = datatype_size(f.datatype);
    if (size == 0) c.fail("PointCloud2 field '" + f.name + "' has unknown datatype " + std::to_string(f.datatype));
    if (static_cast<uint64_t>(f.offset) + size * std::max<uint32_t>(f.count, 1) > m.point_step)
      c.fail("PointCloud2 field '" + f.name + "' at offset " + std::to_string(f.offset) + " does not fit in point_step " +
             std::to_string(m.point_step));
  }
  m.data.assign(data.begin(), data.begin() + static_cast<std::ptrdiff_t>(expected));
  return m;
}

std::string encode_point_cloud2(const PointCloud2& m) {
  std::string out;
  out.reserve(64 + m.data.size() + m.fields.size() * 32);
  put_u32(out, m.seq);
  put_u32(out, m.stamp.sec);
  put_u32(out, m.stamp.nsec);
  put_string(out, m.frame_id);
  put_u32(out, m.height);
  put_u32(out, m.width);
  put_u32(out, static_cast<uint32_t>(m.fields.size()));
  for (const auto& f : m.fields) {
    put_string(out, f.name);
    put_u32(out, f.offset);
    put_u8(out, f.datatype);
    put_u32(out, f.count);
  }
  put_u8(out, m.is_bigendian ? 1 : 0);
  put_u32(out, m.point_step);
  put_u32(out, m.row_step);
  put_u32(out, static_cast<uint32_t>(m.data.size()));
  out.append(reinterpret_cast<const char*>(m.data.data()), m.data.size());
  put_u8(out, m.is_dense ? 1 : 0);
  return out;
}

std::span<const uint8_t> decode_packet_msg(std::span<const uint8_t> message, const std::string& where) {
  ByteCursor c(message, where);
  return c.length_prefixed("PacketMsg.buf");
}

std::string encode_packet_msg(std::span<const uint8_t> packet) {
  std::string out;
  put_u32(out, static_cast<uint32_t>(packet.size()));
  out.append(reinterpret_cast<const char*>(packet.data()), packet.size());
  return out;
}

std::string decode_string_msg(std::span<const uint8_t> message, const std::string& where) {
  ByteCursor c(message, where);
  return c.string("std_msgs/String.data");
}

std::string encode_string_msg(std::string_view text) {
  std::string out;
  put_string(out, text);
  return out;
}

}  // namespace lvo::rosbag
