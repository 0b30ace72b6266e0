#pragma once
// Bounds-checked little-endian reads over a byte span. Every length read from untrusted data is
// checked against the bytes that remain before anything is allocated or copied, and a failure
// names the source, the absolute byte offset and what was expected (lvo::InputError).
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>

#include "lvo/errors.hpp"

namespace lvo::rosbag {

class ByteCursor {
 public:
  /// base_offset: absolute offset of bytes[0] in the source (file offset, or offset inside a
  /// decompressed chunk), only used in error messages together with `where`.
  ByteCursor(std::span<const uint8_t> bytes, std::string where, uint64_t base_offset = 0)
      : bytes_(bytes), where_(std::move(where)), base_(base_offset) {}

  std::size_t remaining() const { return bytes_.size() - pos_; }
  std::size_t position() const { return pos_; }
  uint64_t absolute_offset() const { return base_ + pos_; }
  bool at_end() const { return pos_ == bytes_.size(); }
  const std::string& where() const { return where_; }

  uint8_t u8(std::string_view what) { return take(1, what)[0]; }
  uint16_t u16(std::string_view what) { return le<uint16_t>(take(2, what)); }
  uint32_t u32(std::string_view what) { return le<uint32_t>(take(4, what)); }
  uint64_t u64(std::string_view what) { return le<uint64_t>(take(8, what)); }
  float f32(std::string_view what) {
    const uint32_t bits = u32(what);
    float v;
    std::memcpy(&v, &bits, 4);
    return v;
  }
  double f64(std::string_view what) {
    const uint64_t bits = u64(what);
    double v;
    std::memcpy(&v, &bits, 8);
    return v;
  }
  /// n raw bytes (a view into the underlying span).
  std::span<const uint8_t> bytes(std::size_t n, std::string_view what) { return {take(n, what), n}; }
  /// ROS string / uint8[]: u32 length then that many bytes.
  std::span<const uint8_t> length_prefixed(std::string_view what) {
    const uint32_t n = u32(what);
    return bytes(n, what);
  }
  std::string string(std::string_view what) {
    const auto b = length_prefixed(what);
    return {reinterpret_cast<const char*>(b.data()), b.size()};
  }
  /// A u32 element count whose elements take at least min_element_bytes each: rejected before
  /// any allocation if they could not fit in the remaining bytes.
  uint32_t count(std::size_t min_element_bytes, std::string_view what) {
    const uint64_t at = absolute_offset();
    const uint32_t n = u32(what);
    if (min_element_bytes > 0 && n > remaining() / min_element_bytes)
      fail_at(at, std::string(what) + ": count " + std::to_string(n) + " of >= " + std::to_string(min_element_bytes) +
                      "-byte elements exceeds the " + std::to_string(remaining()) + " bytes left");
    return n;
  }
  void skip(std::size_t n, std::string_view what) { take(n, what); }

  [[noreturn]] void fail(const std::string& message) const { fail_at(absolute_offset(), message); }
  [[noreturn]] void fail_at(uint64_t offset, const std::string& message) const {
    throw InputError(where_ + ": byte " + std::to_string(offset) + ": " + message);
  }

 private:
  const uint8_t* take(std::size_t n, std::string_view what) {
    if (n > remaining())
      fail(std::string("truncated: expected ") + std::to_string(n) + " bytes of " + std::string(what) + ", only " +
           std::to_string(remaining()) + " left");
    const uint8_t* p = bytes_.data() + pos_;
    pos_ += n;
    return p;
  }
  template <typename T>
  static T le(const uint8_t* p) {
    T v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v = static_cast<T>(v | (static_cast<T>(p[i]) << (8 * i)));
    return v;
  }

  std::span<const uint8_t> bytes_;
  std::string where_;
  uint64_t base_ = 0;
  std::size_t pos_ = 0;
};

/// Little-endian appends for writers.
inline void put_u8(std::string& out, uint8_t v) { out.push_back(static_cast<char>(v)); }
inline void put_u32(std::string& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
inline void put_u64(std::string& out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
inline void put_f32(std::string& out, float f) {
  uint32_t bits;
  std::memcpy(&bits, &f, 4);
  put_u32(out, bits);
}
inline void put_string(std::string& out, std::string_view s) {
  put_u32(out, static_cast<uint32_t>(s.size()));
  out.append(s);
}

}  // namespace lvo::rosbag
