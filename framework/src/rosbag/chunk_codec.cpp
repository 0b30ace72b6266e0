#include "lvo/rosbag/chunk_codec.hpp"

#include <bzlib.h>
#include <lz4frame.h>

#include <memory>

#include "lvo/errors.hpp"

namespace lvo::rosbag {

const char* to_string(Compression c) {
  switch (c) {
    case Compression::None: return "none";
    case Compression::Bz2: return "bz2";
    case Compression::Lz4: return "lz4";
  }
  return "?";
}

bool compression_from_string(std::string_view name, Compression& out) {
  if (name == "none") out = Compression::None;
  else if (name == "bz2") out = Compression::Bz2;
  else if (name == "lz4") out = Compression::Lz4;
  else return false;
  return true;
}

namespace {

void decompress_bz2(std::span<const uint8_t> in, std::vector<uint8_t>& out, const std::string& where) {
  // The buffer-to-buffer call reads through a non-const pointer but does not modify the input;
  // it refuses a null destination, which an empty vector may have.
  char empty_dst = 0;
  auto dst_len = static_cast<unsigned int>(out.size());
  const int rc = BZ2_bzBuffToBuffDecompress(out.empty() ? &empty_dst : reinterpret_cast<char*>(out.data()), &dst_len,
                                            const_cast<char*>(reinterpret_cast<const char*>(in.data())),
                                            static_cast<unsigned int>(in.size()), 0, 0);
  if (rc == BZ_OUTBUFF_FULL)
    throw InputError(where + ": bz2 chunk decompresses to more than its declared size " + std::to_string(out.size()));
  if (rc != BZ_OK)
    throw InputError(where + ": bz2 chunk is corrupt (libbz2 error " + std::to_string(rc) +
                     (rc == BZ_UNEXPECTED_EOF ? ", stream ends early)" : ")"));
  if (dst_len != out.size())
    throw InputError(where + ": bz2 chunk decompressed to " + std::to_string(dst_len) + " bytes, header says " +
                     std::to_string(out.size()));
}

struct Lz4Context {
  LZ4F_dctx* ctx = nullptr;
  ~Lz4Context() {
    if (ctx) LZ4F_freeDecompressionContext(ctx);
  }
};

void decompress_lz4(std::span<const uint8_t> in, std::vector<uint8_t>& out, const std::string& where) {
  Lz4Context c;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&c.ctx, LZ4F_VERSION)))
    throw InputError(where + ": cannot create an LZ4 decompression context");
  std::size_t in_pos = 0, out_pos = 0;
  std::size_t hint = 1;
  while (hint != 0) {
    std::size_t src_size = in.size() - in_pos, dst_size = out.size() - out_pos;
    if (src_size == 0)
      throw InputError(where + ": lz4 chunk ends inside the frame after " + std::to_string(out_pos) + " of " +
                       std::to_string(out.size()) + " bytes");
    // A frame that wants to write past the declared size is corrupt; stop before it can.
    uint8_t overflow_probe = 0;
    uint8_t* dst = dst_size ? out.data() + out_pos : &overflow_probe;
    if (dst_size == 0) dst_size = 1;
    hint = LZ4F_decompress(c.ctx, dst, &dst_size, in.data() + in_pos, &src_size, nullptr);
    if (LZ4F_isError(hint))
      throw InputError(where + ": lz4 chunk is not a valid LZ4 frame at payload byte " + std::to_string(in_pos) + " (" +
                       LZ4F_getErrorName(hint) + ")");
    if (dst == &overflow_probe && dst_size > 0)
      throw InputError(where + ": lz4 chunk decompresses to more than its declared size " + std::to_string(out.size()));
    in_pos += src_size;
    out_pos += dst == &overflow_probe ? 0 : dst_size;
    if (src_size == 0 && dst_size == 0 && hint != 0)
      throw InputError(where + ": lz4 chunk makes no progress at payload byte " + std::to_string(in_pos));
  }
  if (out_pos != out.size())
    throw InputError(where + ": lz4 chunk decompressed to " + std::to_string(out_pos) + " bytes, header says " +
                     std::to_string(out.size()));
}

}  // namespace

void decompress_chunk(Compression c, std::span<const uint8_t> payload, uint32_t uncompressed_bytes,
                      std::vector<uint8_t>& out, const std::string& where) {
  out.resize(uncompressed_bytes);
  switch (c) {
    case Compression::None:
      if (payload.size() != uncompressed_bytes)
        throw InputError(where + ": uncompressed chunk has " + std::to_string(payload.size()) +
                         " data bytes, header 'size' says " + std::to_string(uncompressed_bytes));
      std::copy(payload.begin(), payload.end(), out.begin());
      return;
    case Compression::Bz2: decompress_bz2(payload, out, where); return;
    case Compression::Lz4: decompress_lz4(payload, out, where); return;
  }
}

std::string compress_chunk(Compression c, std::string_view raw) {
  switch (c) {
    case Compression::None: return std::string(raw);
    case Compression::Bz2: {
      // Worst case documented by libbz2: 1% + 600 bytes more than the input.
      std::string out(raw.size() + raw.size() / 100 + 601, '\0');
      auto len = static_cast<unsigned int>(out.size());
      const int rc = BZ2_bzBuffToBuffCompress(out.data(), &len, const_cast<char*>(raw.data()),
                                              static_cast<unsigned int>(raw.size()), 9, 0, 0);
      if (rc != BZ_OK) throw std::runtime_error("bz2 compression failed (" + std::to_string(rc) + ")");
      out.resize(len);
      return out;
    }
    case Compression::Lz4: {
      LZ4F_preferences_t prefs{};
      prefs.frameInfo.blockSizeID = LZ4F_max1MB;
      prefs.frameInfo.blockMode = LZ4F_blockIndependent;
      prefs.frameInfo.contentChecksumFlag = LZ4F_contentChecksumEnabled;
      std::string out(LZ4F_compressFrameBound(raw.size(), &prefs), '\0');
      const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), raw.data(), raw.size(), &prefs);
      if (LZ4F_isError(n)) throw std::runtime_error(std::string("lz4 compression failed: ") + LZ4F_getErrorName(n));
      out.resize(n);
      return out;
    }
  }
  return {};
}

}  // namespace lvo::rosbag
