// Corrupted real inputs must give InputError or fewer frames, never a crash, hang or a foreign
// exception type (run under ASan/UBSan to make "never crash" meaningful).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "lvo/errors.hpp"
#include "lvo/ouster/metadata_json.hpp"
#include "lvo/scan_source.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
}  // namespace

TEST(OusterRobustness, BitFlippedPcapsNeverCrash) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto pcaps = data / "pcaps";
  const std::string original = slurp(pcaps / "OS-1-128_v2.3.0_1024x10_lb_n3.pcap");
  lvo::test::TempDir tmp("lvo_flip");
  std::mt19937 rng(7);
  lvo::SourceOptions opt;
  opt.metadata_path = (pcaps / "OS-1-128_v2.3.0_1024x10.json").string();
  for (int trial = 0; trial < 12; ++trial) {
    std::string bytes = original;
    const int flips = trial < 6 ? 20 : 2000;  // few (mostly pixel data) or many (headers too)
    for (int i = 0; i < flips; ++i) bytes[rng() % bytes.size()] ^= static_cast<char>(1u << (rng() % 8));
    const auto path = tmp.path() / "flipped.pcap";
    std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    int frames = 0;
    try {
      auto src = lvo::open_scan_source(path.string(), opt);
      while (auto scan = src->next()) {
        ++frames;
        ASSERT_EQ(scan->range_m.size(), 128u * 1024u);
      }
    } catch (const lvo::InputError&) {
      // acceptable: e.g. a record length turned absurd
    }
    EXPECT_LE(frames, 4) << "trial " << trial;
  }
}

TEST(OusterRobustness, TruncatedAndMangledMetadataOnlyThrowsInputError) {
  LVO_REQUIRE_OUSTER_DATA(data);
  std::mt19937 rng(11);
  for (const char* name : {"3_0_1_os-122246000293-128.json", "2_5_0_os-992146000760-128_legacy.json"}) {
    const std::string text = slurp(data / "metadata" / name);
    for (int trial = 0; trial < 60; ++trial) {
      std::string t = text;
      if (trial < 30) {
        t.resize(rng() % t.size());
      } else {
        for (int i = 0; i < 5; ++i) t[rng() % t.size()] = "{}[]\",:0-e. x"[rng() % 13];
      }
      try {
        lvo::ouster::parse_metadata_text(t, name);
      } catch (const lvo::InputError& e) {
        EXPECT_EQ(std::string(e.what()).rfind(name, 0), 0u) << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << name << " trial " << trial << ": non-InputError exception: " << e.what();
      }
    }
  }
}
