#include "lvo/scan_source.hpp"

#include <filesystem>
#include <fstream>
#include <memory>

#include "lvo/errors.hpp"
#include "lvo/ouster/metadata_json.hpp"
#include "lvo/ouster/pcap_file.hpp"
#include "lvo/ouster/pcap_scan_source.hpp"
#include "lvo/rosbag/bag_reader.hpp"
#include "lvo/sources/bag_scan_source.hpp"
#include "lvo/sources/folder_scan_source.hpp"
#include "lvo/sources/udp_scan_source.hpp"

namespace lvo {

namespace fs = std::filesystem;

std::string default_metadata_path(const std::string& input_path) {
  return fs::path(input_path).replace_extension(".json").string();
}

std::string supported_input_formats() {
  return "pcap (classic libpcap capture of Ouster lidar UDP packets, with its metadata JSON); "
         "bag (ROS1 bag v2.0 with sensor_msgs/PointCloud2 or ouster_ros/PacketMsg lidar packets); "
         "kitti (folder of KITTI velodyne *.bin scans); pcd / ply (folder of PCD or PLY clouds); "
         "udp (live sensor: udp://HOST:PORT with -m metadata JSON)";
}

namespace {

std::unique_ptr<ScanSource> open_pcap(const std::string& input_path, const SourceOptions& options) {
  std::error_code ec;
  const bool explicit_meta = !options.metadata_path.empty();
  const std::string meta = explicit_meta ? options.metadata_path : default_metadata_path(input_path);
  if (!fs::exists(meta, ec))
    throw InputError(input_path + ": metadata JSON not found: tried " + meta +
                     (explicit_meta ? std::string(" (given with -m)")
                                    : std::string(" (same name as the pcap); name it with -m/--meta <file.json>")));
  auto sensor = std::make_shared<const SensorInfo>(ouster::parse_metadata_file(meta));
  return std::make_unique<ouster::PcapScanSource>(input_path, std::move(sensor), options);
}

/// The format a path holds, from its scheme, folder contents or first bytes; "" if unknown.
std::string detect_format(const std::string& input_path, std::string& detail) {
  if (input_path.rfind("udp://", 0) == 0) return "udp";
  std::error_code ec;
  if (!fs::exists(input_path, ec))
    throw InputError(input_path + ": no such file; expected a recording (" + supported_input_formats() + ")");
  if (fs::is_directory(input_path, ec)) {
    const std::string f = sources::detect_folder_format(input_path);
    if (f.empty()) detail = " (folder without *.bin, *.pcd or *.ply files)";
    return f;
  }
  std::ifstream in(input_path, std::ios::binary);
  if (!in) throw InputError(input_path + ": cannot open file for reading");
  uint8_t magic[16] = {};
  in.read(reinterpret_cast<char*>(magic), sizeof magic);
  const auto got = static_cast<std::size_t>(in.gcount());
  if (rosbag::has_bag_magic(magic, got)) return "bag";
  if (got >= 10 && std::string(reinterpret_cast<char*>(magic), 10) == "#ROSRECORD") return "bag";  // reader names the version
  switch (ouster::detect_capture_magic(magic, got)) {
    case ouster::CaptureMagic::Pcap: return "pcap";
    case ouster::CaptureMagic::PcapNg:
      throw InputError(input_path + ": is a pcapng capture; convert it to classic pcap "
                                    "('editcap -F pcap in.pcapng out.pcap'). Supported: " + supported_input_formats());
    case ouster::CaptureMagic::Unknown: break;
  }
  if (got < 4) detail = " (file shorter than 4 bytes)";
  return "";
}

}  // namespace

std::unique_ptr<ScanSource> open_scan_source(const std::string& input_path, const SourceOptions& options) {
  std::string detail;
  const std::string format = options.format.empty() ? detect_format(input_path, detail) : options.format;
  if (format == "udp") return sources::open_udp_source(input_path, options);
  if (format == "pcap") return open_pcap(input_path, options);
  if (format == "bag") return sources::open_bag_source(input_path, options);
  if (format == "kitti" || format == "pcd" || format == "ply") return sources::open_folder_source(input_path, format, options);
  if (!options.format.empty())
    throw ConfigError("--format '" + options.format + "' is not one of pcap, bag, kitti, pcd, ply, udp");
  throw InputError(input_path + ": unknown input format" + detail + "; supported: " + supported_input_formats());
}

}  // namespace lvo
