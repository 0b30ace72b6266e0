// BagWriter -> BagReader round trips on synthetic messages: topic selection, time order across
// chunks, the index (counts without decompression), unindexed sequential reading, and records
// the reader refuses with a message naming the byte offset.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "inputs/input_test_util.hpp"
#include "lvo/errors.hpp"
#include "lvo/rosbag/bag_reader.hpp"
#include "lvo/rosbag/bag_writer.hpp"
#include "lvo/rosbag/ros_messages.hpp"
#include "support/test_data.hpp"

using namespace lvo::rosbag;
using lvo::test::TempDir;

namespace {

std::string message_text(int topic, int i) {
  std::string s(1, 't');  // appends, not "t" + std::to_string(): GCC 12 reports a false -Wrestrict
  s += std::to_string(topic);
  s += "-m";
  s += std::to_string(i);
  s.append(static_cast<std::size_t>(i % 7) * 1000, 'x');
  return s;
}

/// 3 topics, 200 messages each, interleaved; small chunks so there are many of them.
void write_sample(const std::string& path, Compression c) {
  BagWriter w(path, c, 16 * 1024);
  const uint32_t a = w.add_connection("/a", std::string(kStringType), std::string(kStringMd5), "string data\n");
  const uint32_t b = w.add_connection("b", std::string(kStringType), std::string(kStringMd5), "string data\n");
  const uint32_t p = w.add_connection("/packets", std::string(kPacketMsgType), std::string(kPacketMsgMd5), "uint8[] buf\n");
  for (int i = 0; i < 200; ++i) {
    w.write(a, RosTime::from_ns(1'000'000'000ull + i * 1000ull), encode_string_msg(message_text(0, i)));
    w.write(b, RosTime::from_ns(1'000'000'000ull + i * 1000ull + 500), encode_string_msg(message_text(1, i)));
    const std::string pk = message_text(2, i);
    w.write(p, RosTime::from_ns(1'000'000'000ull + i * 1000ull + 700),
            encode_packet_msg(std::span(reinterpret_cast<const uint8_t*>(pk.data()), pk.size())));
  }
  w.close();
}

std::vector<std::string> read_topic(BagReader& r, const std::string& topic) {
  r.select(r.connections_on_topic(topic));
  std::vector<std::string> out;
  while (auto m = r.next()) {
    const auto* c = r.connection(m->connection);
    out.push_back(c->type == kPacketMsgType ? [&] {
      auto b = decode_packet_msg(m->data, "t");
      return std::string(b.begin(), b.end());
    }()
                                            : decode_string_msg(m->data, "t"));
  }
  return out;
}

}  // namespace

class BagRoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(BagRoundTrip, EveryTopicReadsBackInOrder) {
  TempDir dir;
  const std::string path = (dir.path() / "s.bag").string();
  write_sample(path, GetParam());
  BagReader r(path);
  EXPECT_TRUE(r.indexed());
  ASSERT_EQ(r.connections().size(), 3u);
  EXPECT_GT(r.chunk_infos().size(), 10u);
  for (int t = 0; t < 3; ++t) {
    const std::string topic = t == 0 ? "a" : t == 1 ? "/b" : "packets";  // leading '/' does not matter
    const auto ids = r.connections_on_topic(topic);
    ASSERT_EQ(ids.size(), 1u) << topic;
    EXPECT_EQ(r.message_count(ids[0]), 200u);
    const auto msgs = read_topic(r, topic);
    ASSERT_EQ(msgs.size(), 200u);
    for (int i = 0; i < 200; ++i) EXPECT_EQ(msgs[static_cast<std::size_t>(i)], message_text(t, i));
  }
}

TEST_P(BagRoundTrip, OneTopicReadsOnlyTheChunksHoldingIt) {
  TempDir dir;
  const std::string path = (dir.path() / "s.bag").string();
  {
    // Topic /rare appears in the first chunk only.
    BagWriter w(path, GetParam(), 4096);
    const uint32_t rare = w.add_connection("/rare", std::string(kStringType), std::string(kStringMd5), "");
    const uint32_t bulk = w.add_connection("/bulk", std::string(kStringType), std::string(kStringMd5), "");
    w.write(rare, {1, 0}, encode_string_msg("only"));
    for (int i = 0; i < 100; ++i) w.write(bulk, {2, static_cast<uint32_t>(i)}, encode_string_msg(std::string(1000, 'b')));
    w.close();
  }
  BagReader r(path);
  EXPECT_EQ(read_topic(r, "/rare"), std::vector<std::string>{"only"});
  EXPECT_EQ(r.stats().chunks_read, 1u);
}

TEST_P(BagRoundTrip, UnindexedBagReadsSequentiallyWithTheSameMessages) {
  TempDir dir;
  const std::string path = (dir.path() / "s.bag").string();
  write_sample(path, GetParam());
  auto bytes = lvo::test::read_bytes(path);
  // index_pos = 0 is what a recorder that never closed the bag leaves.
  const std::string key = "index_pos=";
  auto it = std::search(bytes.begin(), bytes.end(), key.begin(), key.end());
  ASSERT_NE(it, bytes.end());
  std::fill(it + static_cast<std::ptrdiff_t>(key.size()), it + static_cast<std::ptrdiff_t>(key.size()) + 8, 0);
  lvo::test::write_bytes(path, bytes);
  BagReader r(path);
  EXPECT_FALSE(r.indexed());
  EXPECT_EQ(r.connections().size(), 3u);
  for (int t = 0; t < 3; ++t) {
    const auto msgs = read_topic(r, t == 0 ? "/a" : t == 1 ? "/b" : "/packets");
    ASSERT_EQ(msgs.size(), 200u);
    EXPECT_EQ(msgs.back(), message_text(t, 199));
  }
}

TEST_P(BagRoundTrip, BagCutShortKeepsTheCompleteChunksBeforeTheCut) {
  TempDir dir;
  const std::string path = (dir.path() / "s.bag").string();
  write_sample(path, GetParam());
  auto bytes = lvo::test::read_bytes(path);
  bytes.resize(bytes.size() / 2);  // index gone, a chunk cut in the middle
  lvo::test::write_bytes(path, bytes);
  BagReader r(path);
  EXPECT_FALSE(r.indexed());
  const auto msgs = read_topic(r, "/a");
  EXPECT_GT(msgs.size(), 20u);
  EXPECT_LT(msgs.size(), 200u);
  for (std::size_t i = 0; i < msgs.size(); ++i) EXPECT_EQ(msgs[i], message_text(0, static_cast<int>(i)));
}

INSTANTIATE_TEST_SUITE_P(All, BagRoundTrip, ::testing::Values(Compression::None, Compression::Bz2, Compression::Lz4),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(BagReader, RefusesWhatIsNotABag) {
  TempDir dir;
  const auto p = dir.path() / "x.bag";
  lvo::test::write_bytes(p, {'#', 'R', 'O', 'S', 'R', 'E', 'C', 'O', 'R', 'D', ' ', 'V', '1', '.', '2', '\n'});
  try {
    BagReader r(p.string());
    FAIL();
  } catch (const lvo::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("version 1.2 is not supported"), std::string::npos) << e.what();
  }
  lvo::test::write_bytes(p, {'h', 'e', 'l', 'l', 'o'});
  EXPECT_THROW(BagReader(p.string()), lvo::InputError);
  lvo::test::write_bytes(p, std::vector<uint8_t>{'#', 'R', 'O', 'S', 'B', 'A', 'G', ' ', 'V', '2', '.', '0', '\n', 1, 0});
  EXPECT_THROW(BagReader(p.string()), lvo::InputError);  // header record cut short
}

TEST(BagReader, OversizedChunkIsRefusedBeforeAllocating) {
  TempDir dir;
  const std::string path = (dir.path() / "s.bag").string();
  write_sample(path, Compression::Lz4);
  BagReaderOptions small;
  small.max_chunk_bytes = 1000;
  BagReader r(path, small);
  r.select(r.connections_on_topic("/a"));
  try {
    r.next();
    FAIL();
  } catch (const lvo::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("more than the limit"), std::string::npos) << e.what();
  }
}
