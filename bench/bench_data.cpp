#include "bench_data.hpp"

#include <cstdlib>
#include <filesystem>

#include "lvo/bench/bench.hpp"
#include "lvo/ouster/metadata_json.hpp"
#include "lvo/ouster/pcap_file.hpp"

namespace fs = std::filesystem;

namespace lvo::microbench {

namespace {

fs::path data_dir() {
  if (const char* env = std::getenv("LVO_DATA_DIR"); env && *env) return fs::path(env) / "ouster-sdk" / "pcaps";
  return fs::path(LVO_SOURCE_DIR).parent_path() / "shared" / "data" / "ouster-sdk" / "pcaps";
}

std::unique_ptr<SampleData> load(std::string& why) {
  const fs::path pcap = data_dir() / "OS-2-128-U1_v2.3.0_1024x10.pcap";
  const fs::path meta = data_dir() / "OS-2-128-U1_v2.3.0_1024x10.json";
  if (!fs::exists(pcap) || !fs::exists(meta)) {
    why = pcap.string() + " not found (set LVO_DATA_DIR to the folder holding ouster-sdk/)";
    return nullptr;
  }
  auto d = std::make_unique<SampleData>();
  d->sensor = std::make_shared<const SensorInfo>(ouster::parse_metadata_file(meta.string()));
  ouster::PcapFile file(pcap.string());
  while (auto datagram = file.next_udp())
    if (datagram->dst_port == d->sensor->udp_port_lidar) d->packets.push_back(std::move(datagram->payload));
  SourceOptions options;
  options.metadata_path = meta.string();
  bench::PreloadedInput in = bench::preload(pcap.string(), options, 1);
  d->scan = *in.scans.front();
  d->scan_yawed = *bench::make_yaw_sequence(d->scan, kYawPx, 2).back();
  return d;
}

}  // namespace

const SampleData* sample_data(std::string* why) {
  static std::string load_error;
  static const std::unique_ptr<SampleData> data = [] {
    try {
      return load(load_error);
    } catch (const std::exception& e) {
      load_error = e.what();
      return std::unique_ptr<SampleData>();
    }
  }();
  if (!data && why) *why = load_error;
  return data.get();
}

}  // namespace lvo::microbench
