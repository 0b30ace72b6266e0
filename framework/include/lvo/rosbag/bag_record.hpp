#pragma once
// ROS1 bag v2.0 records (FORMATS.md 1.2/1.3): <u32 header_len><fields><u32 data_len><data>,
// each field <u32 len><name>=<value> with a raw binary value split at the first '='.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "lvo/rosbag/byte_cursor.hpp"

namespace lvo::rosbag {

enum class Op : uint8_t {
  MessageDefinition = 0x01,  ///< legacy v1.2 only
  MessageData = 0x02,
  BagHeader = 0x03,
  IndexData = 0x04,
  Chunk = 0x05,
  ChunkInfo = 0x06,
  Connection = 0x07,
};

/// Bag times: u32 sec + u32 nsec.
struct RosTime {
  uint32_t sec = 0, nsec = 0;
  uint64_t ns() const { return static_cast<uint64_t>(sec) * 1'000'000'000ull + nsec; }
  static RosTime from_ns(uint64_t ns) { return {static_cast<uint32_t>(ns / 1'000'000'000ull), static_cast<uint32_t>(ns % 1'000'000'000ull)}; }
  auto operator<=>(const RosTime&) const = default;
};

/// The fields of a record header (or of a CONNECTION record's second header block).
class FieldMap {
 public:
  /// Parses the concatenated fields; `cursor` covers exactly the header bytes. record_offset is
  /// where errors from the typed accessors point. Throws InputError on a field without '=' or
  /// overrunning the header.
  static FieldMap parse(ByteCursor cursor, uint64_t record_offset);

  bool has(std::string_view name) const { return find(name) != nullptr; }
  /// Raw value bytes, or nullptr.
  const std::string* find(std::string_view name) const;
  /// Typed accessors: throw InputError naming the file, record offset and field when the field
  /// is missing or has the wrong size.
  uint8_t u8(std::string_view name) const;
  uint32_t u32(std::string_view name) const;
  uint64_t u64(std::string_view name) const;
  RosTime time(std::string_view name) const;
  std::string string(std::string_view name) const;

  /// Serialization for writers: fields in insertion order.
  void add(std::string name, std::string value) { fields_.emplace_back(std::move(name), std::move(value)); }
  std::string serialize() const;

 private:
  const std::string& require(std::string_view name, std::size_t size) const;
  std::vector<std::pair<std::string, std::string>> fields_;
  std::string where_;
  uint64_t offset_ = 0;
};

/// One record: header fields and a view of its data bytes (valid while the underlying buffer is).
struct Record {
  uint64_t offset = 0;  ///< absolute offset of the record (for errors)
  FieldMap header;
  Op op{};
  std::span<const uint8_t> data;
};

/// Reads one record at the cursor (which advances past it). Lengths are validated against the
/// remaining bytes.
Record read_record(ByteCursor& cursor);

/// Appends a record to a writer's buffer.
void append_record(std::string& out, const FieldMap& header, std::string_view data);

/// Value encodings for FieldMap::add.
std::string field_u8(uint8_t v);
std::string field_u32(uint32_t v);
std::string field_u64(uint64_t v);
std::string field_time(RosTime t);

}  // namespace lvo::rosbag
