#pragma once
// Minimal MD5 (RFC 1321) for checking decoded fields against the Ouster SDK's digests.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace lvo::test {

class Md5 {
 public:
  Md5();
  void update(const void* data, std::size_t size);
  /// Finishes the hash and returns it as 32 lowercase hex digits.
  std::string hex_digest();

 private:
  void block(const uint8_t* p);
  std::array<uint32_t, 4> state_;
  std::array<uint8_t, 64> buffer_{};
  uint64_t total_bytes_ = 0;
};

/// MD5 of a byte range, hex.
std::string md5_hex(const void* data, std::size_t size);

}  // namespace lvo::test
