// libFuzzer target: arbitrary bytes as a ROS1 bag file. Opens it (index or sequential scan),
// iterates every connection's messages and decodes the message types lidarvo reads. Anything but
// lvo::InputError escaping, a crash, a leak or an allocation past -rss_limit_mb is a bug.
#include <spdlog/spdlog.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <unistd.h>

#include "lvo/errors.hpp"
#include "lvo/rosbag/bag_reader.hpp"
#include "lvo/rosbag/ros_messages.hpp"

namespace {
std::string scratch_file() {
  return "/tmp/lvo_bag_fuzz_" + std::to_string(::getpid()) + ".bag";  // readers take paths
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_level(spdlog::level::off);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = scratch_file();
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  try {
    lvo::rosbag::BagReaderOptions options;
    options.max_chunk_bytes = 16u << 20;  // keep every case within the fuzzer's memory limit
    lvo::rosbag::BagReader bag(path, options);
    std::vector<uint32_t> all;
    for (const auto& c : bag.connections()) all.push_back(c.id);
    bag.select(all);
    for (int n = 0; n < 100000; ++n) {
      auto m = bag.next();
      if (!m) break;
      const auto* c = bag.connection(m->connection);
      try {
        if (c && c->type == lvo::rosbag::kPointCloud2Type) lvo::rosbag::decode_point_cloud2(m->data, "fuzz");
        else if (c && c->type == lvo::rosbag::kPacketMsgType) lvo::rosbag::decode_packet_msg(m->data, "fuzz");
        else lvo::rosbag::decode_string_msg(m->data, "fuzz");
      } catch (const lvo::InputError&) {
      }
    }
  } catch (const lvo::InputError&) {
  }
  return 0;
}
