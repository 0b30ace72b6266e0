// The Ouster SDK's sample bag 512x10_raw.bag (OS-0-128, RNG15_RFL8_NIR8, one frame of lidar
// packets, IMU packets and the metadata JSON on /os_node0/metadata): its structure, and that it
// decodes to the same frame as the pcap path gives for the same packets.
#include <gtest/gtest.h>

#include "e2e/cli_runner.hpp"
#include "inputs/input_test_util.hpp"
#include "lvo/ouster/pcap_scan_source.hpp"
#include "lvo/ouster/metadata_json.hpp"
#include "lvo/rosbag/bag_reader.hpp"
#include "lvo/rosbag/bag_writer.hpp"
#include "lvo/rosbag/ros_messages.hpp"
#include "lvo/sources/bag_scan_source.hpp"
#include "support/test_data.hpp"

using namespace lvo;

TEST(RealBag, HasThreeConnectionsInOneUncompressedChunk) {
  LVO_REQUIRE_OUSTER_DATA(data);
  rosbag::BagReader bag((data / "bags" / "512x10_raw.bag").string());
  EXPECT_TRUE(bag.indexed());
  ASSERT_EQ(bag.connections().size(), 3u);
  ASSERT_EQ(bag.chunk_infos().size(), 1u);
  const auto lidar = bag.connections_on_topic("/os_node0/lidar_packets");
  const auto imu = bag.connections_on_topic("/os_node0/imu_packets");
  const auto meta = bag.connections_on_topic("/os_node0/metadata");
  ASSERT_EQ(lidar.size(), 1u);
  ASSERT_EQ(imu.size(), 1u);
  ASSERT_EQ(meta.size(), 1u);
  EXPECT_EQ(bag.connection(lidar[0])->type, rosbag::kPacketMsgType);
  EXPECT_EQ(bag.connection(lidar[0])->md5sum, rosbag::kPacketMsgMd5);
  EXPECT_EQ(bag.connection(meta[0])->type, rosbag::kStringType);
  EXPECT_EQ(bag.message_count(lidar[0]), 32u);
  EXPECT_EQ(bag.message_count(imu[0]), 10u);
  EXPECT_EQ(bag.message_count(meta[0]), 1u);
  // The default topic is the lidar packets, never the IMU packets (same message type).
  EXPECT_EQ(sources::choose_bag_topic(bag, "").topic, "/os_node0/lidar_packets");
  bag.select(lidar);
  std::size_t n = 0;
  while (auto m = bag.next()) {
    EXPECT_EQ(rosbag::decode_packet_msg(m->data, "t").size(), 8448u);  // RNG15, 128 px, 16 columns
    ++n;
  }
  EXPECT_EQ(n, 32u);
}

TEST(RealBag, MetadataTopicDescribesTheSensor) {
  LVO_REQUIRE_OUSTER_DATA(data);
  rosbag::BagReader bag((data / "bags" / "512x10_raw.bag").string());
  const auto text = sources::read_bag_metadata(bag);
  ASSERT_TRUE(text);
  const SensorInfo s = ouster::parse_metadata_text(*text, "bag metadata");
  EXPECT_EQ(s.prod_line, "OS-0-128");
  EXPECT_EQ(s.columns_per_frame, 512);
  EXPECT_EQ(s.pixels_per_column, 128);
  EXPECT_EQ(s.udp_profile, UdpProfile::Rng15Rfl8Nir8);
  EXPECT_EQ(s.initialization_id, 9599939u);
}

TEST(RealBag, DecodesToTheFramePcapDecodingGives) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto bag_path = data / "bags" / "512x10_raw.bag";
  auto bag_scans = test::read_all_scans(bag_path.string());
  ASSERT_EQ(bag_scans.size(), 1u);
  const LidarScan& s = bag_scans[0];
  EXPECT_EQ(s.width, 512);
  EXPECT_EQ(s.height, 128);
  EXPECT_EQ(s.frame_id, 1798u);
  EXPECT_FALSE(s.has_signal()) << "RNG15 has no signal channel";
  EXPECT_TRUE(s.has_near_ir());
  std::size_t valid = 0;
  for (auto v : s.valid) valid += v;
  EXPECT_GT(valid, 128u * 512u / 4);
  for (int m = 0; m < 512; ++m) EXPECT_EQ(s.column_valid[m], 1) << m;

  // The same packets in a pcap (lvo convert copies them packet for packet), through the pcap reader.
  test::TempDir dir;
  const auto pcap = dir.path() / "same.pcap";
  const auto r = test::run_lvo({"convert", "-i", bag_path.string(), "-o", pcap.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto sensor = std::make_shared<const SensorInfo>(ouster::parse_metadata_file((dir.path() / "same.json").string()));
  ouster::PcapScanSource pcap_source(pcap.string(), sensor, {});
  const auto pcap_scans = test::read_all_scans(pcap_source);
  ASSERT_EQ(pcap_scans.size(), 1u);
  test::expect_same_scan(pcap_scans[0], s);
  EXPECT_EQ(pcap_scans[0].frame_id, s.frame_id);
}

TEST(RealBag, PacketsWithoutMetadataAreAClearError) {
  LVO_REQUIRE_OUSTER_DATA(data);
  // Strip the metadata topic by copying only the lidar packets into a new bag.
  test::TempDir dir;
  const auto out = dir.path() / "nometa.bag";
  {
    rosbag::BagReader in((data / "bags" / "512x10_raw.bag").string());
    rosbag::BagWriter w(out.string(), rosbag::Compression::None);
    const uint32_t c = w.add_connection("/os_node/lidar_packets", std::string(rosbag::kPacketMsgType),
                                        std::string(rosbag::kPacketMsgMd5), "uint8[] buf\n");
    in.select(in.connections_on_topic("/os_node0/lidar_packets"));
    while (auto m = in.next()) w.write(c, m->time, std::string(m->data.begin(), m->data.end()));
    w.close();
  }
  try {
    sources::open_bag_source(out.string(), {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no metadata"), std::string::npos) << e.what();
  }
  // With -m it decodes.
  SourceOptions o;
  rosbag::BagReader in((data / "bags" / "512x10_raw.bag").string());
  const auto json = dir.path() / "meta.json";
  const auto text = sources::read_bag_metadata(in);
  ASSERT_TRUE(text);
  test::write_bytes(json, {text->begin(), text->end()});
  o.metadata_path = json.string();
  EXPECT_EQ(test::read_all_scans(out.string(), o).size(), 1u);
}

TEST(RealBag, TopicOptionChoosesOrNamesTheTopics) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto bag = (data / "bags" / "512x10_raw.bag").string();
  const std::string config = (test::source_dir() / "configs" / "default.yaml").string();
  test::TempDir dir;
  const auto missing = test::run_lvo({"run", "-c", config, "-i", bag, "--topic", "/nope", "-o", (dir.path() / "a").string()});
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_NE(missing.err.find("/os_node0/lidar_packets (ouster_ros/PacketMsg)"), std::string::npos) << missing.err;
  const auto wrong_type = test::run_lvo({"run", "-c", config, "-i", bag, "--topic", "os_node0/metadata", "-o", (dir.path() / "b").string()});
  EXPECT_EQ(wrong_type.exit_code, 3);
  EXPECT_NE(wrong_type.err.find("has type std_msgs/String"), std::string::npos) << wrong_type.err;
  const auto forced = test::run_lvo({"run", "-c", config, "-i", bag, "--format", "bag", "--topic", "/os_node0/lidar_packets", "-o",
                                     (dir.path() / "c").string(), "--no-progress"});
  EXPECT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_EQ(test::data_lines((dir.path() / "c" / "trajectory.tum").string()).size(), 1u);
  const auto bad_format = test::run_lvo({"run", "-c", config, "-i", bag, "--format", "mp4", "-o", (dir.path() / "d").string()});
  EXPECT_EQ(bad_format.exit_code, 2) << bad_format.err;
}
