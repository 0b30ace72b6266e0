// Truncated and corrupted bags and pcaps (cuts and byte flips made here from real data): every
// case ends with a clear InputError naming the file, or with complete scans -- for cuts, exactly
// the first scans of the intact file -- and never crashes or hangs.
#include <gtest/gtest.h>

#include <chrono>

#include "e2e/cli_runner.hpp"
#include "inputs/input_test_util.hpp"
#include "lvo/errors.hpp"
#include "lvo/rosbag/bag_reader.hpp"
#include "support/test_data.hpp"

using namespace lvo;
namespace fs = std::filesystem;

namespace {

struct Outcome {
  std::vector<LidarScan> scans;
  std::string error;  ///< InputError/ConfigError text, empty if none
  double seconds = 0;
};

Outcome read_damaged(const fs::path& file, const SourceOptions& o) {
  Outcome out;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    auto src = open_scan_source(file.string(), o);
    while (auto s = src->next()) {
      out.scans.push_back(std::move(*s));
      if (out.scans.size() > 10) break;  // more scans than the file holds would be a bug
    }
  } catch (const InputError& e) {
    out.error = e.what();
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

struct Damage {
  std::string name;
  std::size_t cut_at = 0;   ///< keep this many bytes (0: no cut)
  std::size_t flip_at = 0;  ///< xor this byte with 0xFF (0: no flip)
};

void check_table(const fs::path& intact, const std::vector<Damage>& table, const SourceOptions& o) {
  const auto bytes = test::read_bytes(intact);
  const auto reference = read_damaged(intact, o).scans;
  ASSERT_FALSE(reference.empty());
  test::TempDir dir;
  for (const Damage& d : table) {
    SCOPED_TRACE(d.name);
    auto b = bytes;
    if (d.cut_at) b.resize(std::min(d.cut_at, b.size()));
    if (d.flip_at && d.flip_at < b.size()) b[d.flip_at] ^= 0xFF;
    const fs::path f = dir.path() / ("damaged" + intact.extension().string());
    test::write_bytes(f, b);
    const Outcome r = read_damaged(f, o);
    EXPECT_LT(r.seconds, 20.0);
    EXPECT_LE(r.scans.size(), reference.size());
    if (!r.error.empty()) {
      EXPECT_NE(r.error.find("damaged"), std::string::npos) << "error must name the file: " << r.error;
    }
    if (d.cut_at && !d.flip_at) {
      // A cut loses the scans after it, never alters the ones before it (the last one delivered may
      // be the cut frame itself, kept with its missing columns invalid).
      for (std::size_t i = 0; i + 1 < r.scans.size(); ++i) test::expect_same_scan(reference[i], r.scans[i]);
    }
  }
}

}  // namespace

TEST(Damage, PacketBagCutsAndFlips) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto s = test::lb_n3(data);
  test::TempDir dir;
  const auto bag = dir.path() / "pk.bag";
  for (const char* c : {"none", "lz4"}) {
    SCOPED_TRACE(c);
    ASSERT_EQ(test::run_lvo({"convert", "-i", s.pcap.string(), "-m", s.json.string(), "-o", bag.string(), "--content", "packets",
                             "--compression", c})
                  .exit_code,
              0);
    rosbag::BagReader r(bag.string());
    const std::size_t size = fs::file_size(bag), first = r.first_record_pos();
    const std::size_t chunk2 = r.chunk_infos().at(1).chunk_pos;
    const std::vector<Damage> table = {
        {"cut in magic", 5}, {"cut in file header", 100}, {"cut after file header", first}, {"cut in first chunk header", first + 20},
        {"cut in first chunk", first + 40000}, {"cut at second chunk", chunk2}, {"cut mid file", size / 2},
        {"cut before index end", size - 10}, {"cut last byte", size - 1},
        {"flip magic", 0, 3}, {"flip file header op", 0, 13 + 4 + 4 + 3}, {"flip index_pos", 0, 13 + 4 + 4 + 10 + 7},
        {"flip first chunk header length", 0, first + 1}, {"flip first chunk data", 0, first + 5000},
        {"flip second chunk size field", 0, chunk2 + 30}, {"flip near the end (chunk infos)", 0, size - 20},
        {"flip in connections", 0, size - 600}, {"flip mid file", 0, size / 2},
    };
    check_table(bag, table, {});
  }
}

TEST(Damage, PointCloudBagCutsAndFlips) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto s = test::lb_n3(data);
  test::TempDir dir;
  const auto bag = dir.path() / "pts.bag";
  ASSERT_EQ(test::run_lvo({"convert", "-i", s.pcap.string(), "-m", s.json.string(), "-o", bag.string(), "--compression", "bz2"}).exit_code, 0);
  const std::size_t size = fs::file_size(bag);
  rosbag::BagReader r(bag.string());
  const std::size_t chunk2 = r.chunk_infos().at(1).chunk_pos;
  check_table(bag,
              {{"cut in first chunk", r.first_record_pos() + 1000}, {"cut at second chunk", chunk2}, {"cut in third chunk", size - 1000},
               {"flip in first chunk", 0, r.first_record_pos() + 3000}, {"flip in second chunk", 0, chunk2 + 100000},
               {"flip in index", 0, size - 50}},
              {});
}

TEST(Damage, PcapCuts) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto s = test::lb_n3(data);
  SourceOptions o;
  o.metadata_path = s.json.string();
  const std::size_t size = fs::file_size(s.pcap);
  check_table(s.pcap,
              {{"cut in global header", 10}, {"cut after global header", 24}, {"cut in first record header", 30},
               {"cut in first fragment", 700}, {"cut at a third", size / 3}, {"cut at two thirds", 2 * size / 3},
               {"cut last byte", size - 1}, {"flip magic", 0, 1}, {"flip first record length", 0, 24 + 9},
               {"flip link type", 0, 20}},
              o);
}
