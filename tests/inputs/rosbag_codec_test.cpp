// Chunk compression and record framing: round trips, the LZ4 frame parameters roslz4 writes
// (FORMATS.md 1.4), and clear errors for corrupt or mis-sized payloads.
#include <gtest/gtest.h>

#include <lz4frame.h>

#include <random>

#include "lvo/errors.hpp"
#include "lvo/rosbag/bag_record.hpp"
#include "lvo/rosbag/chunk_codec.hpp"

using namespace lvo::rosbag;

namespace {

std::string sample_payload(std::size_t n) {
  std::mt19937 rng(7);
  std::string s(n, '\0');
  // Half noise, half runs: compressible but not trivially.
  for (std::size_t i = 0; i < n; ++i) s[i] = static_cast<char>((i / 64) % 2 ? rng() & 0xFF : i / 512);
  return s;
}

std::vector<uint8_t> bytes(const std::string& s) { return {s.begin(), s.end()}; }

}  // namespace

class ChunkCodec : public ::testing::TestWithParam<Compression> {};

TEST_P(ChunkCodec, RoundTripsPayloadsOfManySizes) {
  for (std::size_t n : {0u, 1u, 100u, 70000u, 3u << 20}) {
    const std::string raw = sample_payload(n);
    const auto packed = bytes(compress_chunk(GetParam(), raw));
    std::vector<uint8_t> out;
    decompress_chunk(GetParam(), packed, static_cast<uint32_t>(n), out, "test");
    EXPECT_EQ(std::string(out.begin(), out.end()), raw) << to_string(GetParam()) << " " << n;
  }
}

TEST_P(ChunkCodec, WrongDeclaredSizeIsAnInputError) {
  const std::string raw = sample_payload(5000);
  const auto packed = bytes(compress_chunk(GetParam(), raw));
  std::vector<uint8_t> out;
  EXPECT_THROW(decompress_chunk(GetParam(), packed, 4999, out, "test"), lvo::InputError);
  EXPECT_THROW(decompress_chunk(GetParam(), packed, 5001, out, "test"), lvo::InputError);
}

TEST(ChunkCodecStreams, TruncatedPayloadIsAnInputError) {
  for (Compression c : {Compression::Bz2, Compression::Lz4}) {
    const std::string raw = sample_payload(200000);
    auto packed = bytes(compress_chunk(c, raw));
    for (std::size_t keep : {std::size_t{0}, std::size_t{3}, packed.size() / 2, packed.size() - 1}) {
      std::vector<uint8_t> cut(packed.begin(), packed.begin() + static_cast<std::ptrdiff_t>(keep)), out;
      EXPECT_THROW(decompress_chunk(c, cut, 200000, out, "test"), lvo::InputError) << to_string(c) << " " << keep;
    }
  }
}

TEST_P(ChunkCodec, FlippedBytesNeverCrash) {
  const std::string raw = sample_payload(100000);
  const auto packed = bytes(compress_chunk(GetParam(), raw));
  int errors = 0;
  for (std::size_t at = 0; at < packed.size(); at += packed.size() / 37 + 1) {
    auto bad = packed;
    bad[at] ^= 0x5A;
    std::vector<uint8_t> out;
    try {
      decompress_chunk(GetParam(), bad, 100000, out, "test");
      EXPECT_EQ(out.size(), 100000u);
    } catch (const lvo::InputError&) {
      ++errors;
    }
  }
  // bz2 and lz4 carry checksums: nearly every flip must be detected.
  if (GetParam() != Compression::None) {
    EXPECT_GT(errors, 30);
  }
}

INSTANTIATE_TEST_SUITE_P(All, ChunkCodec, ::testing::Values(Compression::None, Compression::Bz2, Compression::Lz4),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(Lz4Frame, HasTheParametersRoslz4Writes) {
  const auto f = bytes(compress_chunk(Compression::Lz4, sample_payload(3u << 20)));
  ASSERT_GE(f.size(), 7u);
  EXPECT_EQ(f[0], 0x04);
  EXPECT_EQ(f[1], 0x22);
  EXPECT_EQ(f[2], 0x4D);
  EXPECT_EQ(f[3], 0x18);
  const uint8_t flg = f[4], bd = f[5];
  EXPECT_EQ(flg >> 6, 1) << "version 01";
  EXPECT_TRUE(flg & 0x20) << "independent blocks";
  EXPECT_FALSE(flg & 0x10) << "no block checksum";
  EXPECT_TRUE(flg & 0x04) << "content checksum";
  EXPECT_EQ((bd >> 4) & 7, 6) << "1 MiB blocks";
}

TEST(Lz4Frame, RawBlockFormatIsRejected) {
  // A payload without the frame magic (as a raw-block writer would produce) must not decode.
  std::vector<uint8_t> not_a_frame = {0x1F, 'a', 'b', 'c', 'd', 0, 0, 0, 0};
  std::vector<uint8_t> out;
  EXPECT_THROW(decompress_chunk(Compression::Lz4, not_a_frame, 4, out, "test"), lvo::InputError);
}

TEST(Records, FieldsSplitAtTheFirstEqualsAndKeepBinaryValues) {
  FieldMap h;
  h.add("op", field_u8(2));
  h.add("topic", "/a=b");
  h.add("time", field_time({5, 7}));
  std::string rec;
  append_record(rec, h, "payload");
  const std::vector<uint8_t> b(rec.begin(), rec.end());
  ByteCursor c(b, "mem");
  const Record r = read_record(c);
  EXPECT_EQ(r.op, Op::MessageData);
  EXPECT_EQ(r.header.string("topic"), "/a=b");
  EXPECT_EQ(r.header.time("time"), (RosTime{5, 7}));
  EXPECT_EQ(std::string(r.data.begin(), r.data.end()), "payload");
  EXPECT_TRUE(c.at_end());
}

TEST(Records, LengthsPastTheBufferAreErrorsNamingTheOffset) {
  FieldMap h;
  h.add("op", field_u8(2));
  std::string rec;
  append_record(rec, h, "payload");
  for (std::size_t cut = 0; cut < rec.size(); ++cut) {
    const std::vector<uint8_t> b(rec.begin(), rec.begin() + static_cast<std::ptrdiff_t>(cut));
    ByteCursor c(b, "mem.bag", 100);
    try {
      read_record(c);
      ADD_FAILURE() << "cut at " << cut << " accepted";
    } catch (const lvo::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("mem.bag: byte 1"), std::string::npos) << e.what();
    }
  }
  // A header field claiming more bytes than the header holds.
  std::string bad;
  put_u32(bad, 8);
  put_u32(bad, 1000);
  bad += "op=\x02";
  put_u32(bad, 0);
  const std::vector<uint8_t> b(bad.begin(), bad.end());
  ByteCursor c(b, "mem.bag");
  EXPECT_THROW(read_record(c), lvo::InputError);
}

TEST(Records, MissingOrMisSizedFieldsAreNamed) {
  FieldMap h;
  h.add("op", field_u8(5));
  h.add("size", "abc");
  std::string rec;
  append_record(rec, h, "");
  const std::vector<uint8_t> b(rec.begin(), rec.end());
  ByteCursor c(b, "x.bag");
  const Record r = read_record(c);
  try {
    r.header.u32("size");
    FAIL();
  } catch (const lvo::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'size' has 3 bytes, expected 4"), std::string::npos) << e.what();
  }
  EXPECT_THROW(r.header.string("compression"), lvo::InputError);
}
