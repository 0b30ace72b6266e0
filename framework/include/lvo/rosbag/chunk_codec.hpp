#pragma once
// Bag chunk payload compression (FORMATS.md 1.4): "none", "bz2" (one bzip2 stream) and "lz4"
// (one standard LZ4 *frame*, as roslz4 writes it; not the raw block format).
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace lvo::rosbag {

enum class Compression { None, Bz2, Lz4 };

/// "none", "bz2", "lz4".
const char* to_string(Compression c);
/// Inverse of to_string; false for anything else.
bool compression_from_string(std::string_view name, Compression& out);

/// Decompresses a chunk payload into exactly `uncompressed_bytes` bytes. Throws InputError
/// (prefixed with `where`) if the stream is corrupt, ends early, or does not produce exactly
/// that many bytes. The caller bounds uncompressed_bytes before calling (no allocation here
/// beyond `out.resize(uncompressed_bytes)`).
void decompress_chunk(Compression c, std::span<const uint8_t> payload, uint32_t uncompressed_bytes,
                      std::vector<uint8_t>& out, const std::string& where);

/// Compresses a chunk payload (lz4: frame with 1 MiB independent blocks and a content checksum,
/// the parameters roslz4 uses).
std::string compress_chunk(Compression c, std::string_view raw);

}  // namespace lvo::rosbag
