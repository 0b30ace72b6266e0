// `lvo convert` end to end on the real OS-1-128 capture: a bag written from the pcap (each chunk
// compression, clouds or packets) reads back as the same scans and gives, through `lvo run`, the
// same trajectory; the reverse direction (bag -> re-packetized pcap) does too.
#include <gtest/gtest.h>

#include "e2e/cli_runner.hpp"
#include "inputs/input_test_util.hpp"
#include "lvo/rosbag/bag_reader.hpp"
#include "support/test_data.hpp"

using namespace lvo;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> run_trajectory(const std::string& input, const fs::path& out, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"run", "-c", (test::source_dir() / "configs" / "default.yaml").string(), "-i", input,
                                   "-o", out.string(), "--no-progress"};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = test::run_lvo(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return test::data_lines((out / "trajectory.tum").string());
}

}  // namespace

class ConvertToBag : public ::testing::TestWithParam<std::string> {};

TEST_P(ConvertToBag, PointCloudBagGivesTheSameScansAndTrajectory) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto s = test::lb_n3(data);
  test::TempDir dir;
  const auto bag = dir.path() / "lb.bag";
  const auto r = test::run_lvo({"convert", "-i", s.pcap.string(), "-m", s.json.string(), "-o", bag.string(), "--compression", GetParam()});
  ASSERT_EQ(r.exit_code, 0) << r.err;

  rosbag::BagReader reader(bag.string());
  ASSERT_EQ(reader.chunk_infos().size(), 3u);  // a 6.3 MB cloud closes its chunk
  EXPECT_EQ(reader.connections_on_topic("/ouster/points").size(), 1u);
  EXPECT_EQ(reader.connections_on_topic("/ouster/metadata").size(), 1u);

  SourceOptions o;
  o.metadata_path = s.json.string();
  const auto expected = test::read_all_scans(s.pcap.string(), o);
  const auto actual = test::read_all_scans(bag.string());  // metadata from the bag's topic
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) test::expect_same_scan(expected[i], actual[i]);

  const auto t_pcap = run_trajectory(s.pcap.string(), dir.path() / "run_pcap", {"-m", s.json.string()});
  const auto t_bag = run_trajectory(bag.string(), dir.path() / "run_bag");
  ASSERT_EQ(t_pcap.size(), 3u);
  EXPECT_EQ(t_bag, t_pcap);  // bit-identical poses (same text)
}

TEST_P(ConvertToBag, PacketBagGivesTheSameTrajectory) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto s = test::lb_n3(data);
  test::TempDir dir;
  const auto bag = dir.path() / "pk.bag";
  const auto r = test::run_lvo({"convert", "-i", s.pcap.string(), "-m", s.json.string(), "-o", bag.string(), "--content",
                                "packets", "--compression", GetParam()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  rosbag::BagReader reader(bag.string());
  const auto ids = reader.connections_on_topic("/ouster/lidar_packets");
  ASSERT_EQ(ids.size(), 1u);
  EXPECT_EQ(reader.message_count(ids[0]), 192u);  // 3 frames x 64 packets
  EXPECT_EQ(run_trajectory(bag.string(), dir.path() / "run_bag"),
            run_trajectory(s.pcap.string(), dir.path() / "run_pcap", {"-m", s.json.string()}));
}

INSTANTIATE_TEST_SUITE_P(Compressions, ConvertToBag, ::testing::Values("none", "bz2", "lz4"));

TEST(Convert, BagBackToPcapIsReplayableAndGivesTheSameTrajectory) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto s = test::lb_n3(data);
  test::TempDir dir;
  const auto bag = dir.path() / "lb.bag", pcap = dir.path() / "back.pcap";
  ASSERT_EQ(test::run_lvo({"convert", "-i", s.pcap.string(), "-m", s.json.string(), "-o", bag.string()}).exit_code, 0);
  const auto r = test::run_lvo({"convert", "-i", bag.string(), "-o", pcap.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::exists(dir.path() / "back.json"));
  SourceOptions o;
  o.metadata_path = s.json.string();
  const auto expected = test::read_all_scans(s.pcap.string(), o);
  const auto actual = test::read_all_scans(pcap.string());
  ASSERT_EQ(actual.size(), expected.size());
  // Re-packetized: XYZ recomputed from range by the same LUT, so within float rounding.
  for (std::size_t i = 0; i < expected.size(); ++i) test::expect_same_scan(expected[i], actual[i], 1e-5f);
  EXPECT_EQ(run_trajectory(pcap.string(), dir.path() / "run_back"),
            run_trajectory(s.pcap.string(), dir.path() / "run_pcap", {"-m", s.json.string()}));
}

TEST(Convert, UsageErrors) {
  test::TempDir dir;
  EXPECT_EQ(test::run_lvo({"convert", "-i", "x.pcap", "-o", (dir.path() / "out.txt").string()}).exit_code, 2);
  EXPECT_EQ(test::run_lvo({"convert", "-i", "x.pcap", "-o", (dir.path() / "o.bag").string(), "--compression", "zip"}).exit_code, 2);
  EXPECT_EQ(test::run_lvo({"convert", "-i", "udp://0.0.0.0:7502", "-o", (dir.path() / "o.bag").string()}).exit_code, 2);
  const auto missing = test::run_lvo({"convert", "-i", (dir.path() / "nope.pcap").string(), "-o", (dir.path() / "o.bag").string()});
  EXPECT_EQ(missing.exit_code, 3) << missing.err;
  EXPECT_FALSE(fs::exists(dir.path() / "o.bag"));
}
