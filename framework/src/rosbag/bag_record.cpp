#include "lvo/rosbag/bag_record.hpp"

namespace lvo::rosbag {

FieldMap FieldMap::parse(ByteCursor cursor, uint64_t record_offset) {
  FieldMap map;
  map.where_ = cursor.where();
  map.offset_ = record_offset;
  while (!cursor.at_end()) {
    const uint64_t at = cursor.absolute_offset();
    const auto field = cursor.length_prefixed("record header field");
    const std::string_view text(reinterpret_cast<const char*>(field.data()), field.size());
    const auto eq = text.find('=');
    if (eq == std::string_view::npos || eq == 0)
      cursor.fail_at(at, "record header field without 'name=' (expected <u32 len><name>=<value>)");
    map.fields_.emplace_back(std::string(text.substr(0, eq)), std::string(text.substr(eq + 1)));
  }
  return map;
}

const std::string* FieldMap::find(std::string_view name) const {
  for (const auto& [n, v] : fields_)
    if (n == name) return &v;
  return nullptr;
}

const std::string& FieldMap::require(std::string_view name, std::size_t size) const {
  const std::string* v = find(name);
  const std::string at = where_ + ": record at byte " + std::to_string(offset_) + ": ";
  if (!v) throw InputError(at + "header has no '" + std::string(name) + "' field");
  if (size != 0 && v->size() != size)
    throw InputError(at + "record header field '" + std::string(name) + "' has " + std::to_string(v->size()) + " bytes, expected " +
               std::to_string(size));
  return *v;
}

namespace {
uint64_t le_value(const std::string& v) {
  uint64_t x = 0;
  for (std::size_t i = 0; i < v.size(); ++i) x |= static_cast<uint64_t>(static_cast<uint8_t>(v[i])) << (8 * i);
  return x;
}
}  // namespace

uint8_t FieldMap::u8(std::string_view name) const {
  return static_cast<uint8_t>(le_value(require(name, 1)));
}
uint32_t FieldMap::u32(std::string_view name) const {
  return static_cast<uint32_t>(le_value(require(name, 4)));
}
uint64_t FieldMap::u64(std::string_view name) const { return le_value(require(name, 8)); }
RosTime FieldMap::time(std::string_view name) const {
  const std::string& v = require(name, 8);
  return {static_cast<uint32_t>(le_value(v.substr(0, 4))), static_cast<uint32_t>(le_value(v.substr(4, 4)))};
}
std::string FieldMap::string(std::string_view name) const { return require(name, 0); }

std::string FieldMap::serialize() const {
  std::string out;
  for (const auto& [n, v] : fields_) {
    put_u32(out, static_cast<uint32_t>(n.size() + 1 + v.size()));
    out += n;
    out += '=';
    out += v;
  }
  return out;
}

Record read_record(ByteCursor& cursor) {
  Record r;
  r.offset = cursor.absolute_offset();
  const uint32_t header_len = cursor.u32("record header length");
  const uint64_t header_at = cursor.absolute_offset();
  const auto header_bytes = cursor.bytes(header_len, "record header");
  r.header = FieldMap::parse(ByteCursor(header_bytes, cursor.where(), header_at), r.offset);
  const uint32_t data_len = cursor.u32("record data length");
  r.data = cursor.bytes(data_len, "record data");
  // Build the op error against the record start so the message points at the right place.
  const std::string* op = r.header.find("op");
  if (!op || op->size() != 1) cursor.fail_at(r.offset, "record header has no 1-byte 'op' field");
  const auto code = static_cast<uint8_t>((*op)[0]);
  if (code < 0x01 || code > 0x07) cursor.fail_at(r.offset, "unknown record op " + std::to_string(code) + " (expected 1..7)");
  r.op = static_cast<Op>(code);
  return r;
}

void append_record(std::string& out, const FieldMap& header, std::string_view data) {
  const std::string h = header.serialize();
  put_u32(out, static_cast<uint32_t>(h.size()));
  out += h;
  put_u32(out, static_cast<uint32_t>(data.size()));
  out.append(data);
}

std::string field_u8(uint8_t v) { return std::string(1, static_cast<char>(v)); }
std::string field_u32(uint32_t v) {
  std::string s;
  put_u32(s, v);
  return s;
}
std::string field_u64(uint64_t v) {
  std::string s;
  put_u64(s, v);
  return s;
}
std::string field_time(RosTime t) {
  std::string s;
  put_u32(s, t.sec);
  put_u32(s, t.nsec);
  return s;
}

}  // namespace lvo::rosbag
