#pragma once
// ROS1 serialization (FORMATS.md 1.7) of the messages lidarvo reads and writes from bags:
// sensor_msgs/PointCloud2, ouster_ros/PacketMsg, std_msgs/String. Decoders validate every
// length against the message bytes; encoders produce what rosbag would record.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "lvo/rosbag/bag_record.hpp"

namespace lvo::rosbag {

/// Type names and md5 sums as they appear in CONNECTION records.
inline constexpr std::string_view kPointCloud2Type = "sensor_msgs/PointCloud2";
inline constexpr std::string_view kPointCloud2Md5 = "1158d486dd51d683ce2f1be655c3c181";
inline constexpr std::string_view kPacketMsgType = "ouster_ros/PacketMsg";
inline constexpr std::string_view kPacketMsgMd5 = "4f7b5949e76f86d01e96b0e33ba9b5e3";
inline constexpr std::string_view kStringType = "std_msgs/String";
inline constexpr std::string_view kStringMd5 = "992ce8a1687cec8c8bd883ec73ca41d1";

/// Full message_definition text (with dependencies) for the CONNECTION records a writer emits.
std::string_view message_definition(std::string_view type);

struct PointField {
  enum Type : uint8_t { Int8 = 1, Uint8 = 2, Int16 = 3, Uint16 = 4, Int32 = 5, Uint32 = 6, Float32 = 7, Float64 = 8 };
  std::string name;
  uint32_t offset = 0;
  uint8_t datatype = 0;
  uint32_t count = 1;
};

/// Bytes of one element of a PointField datatype; 0 for an unknown code.
std::size_t datatype_size(uint8_t datatype);

struct PointCloud2 {
  uint32_t seq = 0;
  RosTime stamp;
  std::string frame_id;
  uint32_t height = 0, width = 0;
  std::vector<PointField> fields;
  bool is_bigendian = false;
  uint32_t point_step = 0, row_step = 0;
  std::vector<uint8_t> data;
  bool is_dense = false;

  const PointField* field(std::string_view name) const;
};

/// `where` names the message in errors (e.g. "bag.bag: /ouster/points message 3").
/// Besides parsing, checks that data holds row_step * height bytes, row_step >= point_step *
/// width, and every field lies inside point_step.
PointCloud2 decode_point_cloud2(std::span<const uint8_t> message, const std::string& where);
std::string encode_point_cloud2(const PointCloud2& cloud);

/// PacketMsg: uint8[] buf -> a view of the packet bytes inside `message`.
std::span<const uint8_t> decode_packet_msg(std::span<const uint8_t> message, const std::string& where);
std::string encode_packet_msg(std::span<const uint8_t> packet);

std::string decode_string_msg(std::span<const uint8_t> message, const std::string& where);
std::string encode_string_msg(std::string_view text);

}  // namespace lvo::rosbag
