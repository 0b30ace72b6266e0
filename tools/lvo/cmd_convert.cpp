// `lvo convert`: any input -> an Ouster pcap (+ metadata JSON) or a ROS1 bag (ouster-ros
// PointCloud2 on /ouster/points, or the raw lidar packets on /ouster/lidar_packets), each with the
// metadata on /ouster/metadata. Packet inputs (pcap, packet bags) are copied packet for packet;
// other inputs are re-packetized from their scans.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <spdlog/spdlog.h>

#include "args.hpp"
#include "commands.hpp"
#include "lvo/errors.hpp"
#include "lvo/ouster/metadata_json.hpp"
#include "lvo/ouster/packet_encoder.hpp"
#include "lvo/ouster/packet_format.hpp"
#include "lvo/ouster/pcap_file.hpp"
#include "lvo/ouster/pcap_writer.hpp"
#include "lvo/rosbag/bag_reader.hpp"
#include "lvo/rosbag/bag_writer.hpp"
#include "lvo/rosbag/ros_messages.hpp"
#include "lvo/scan_source.hpp"
#include "lvo/sources/bag_scan_source.hpp"
#include "lvo/sources/scan_export.hpp"

namespace lvo::cli {

namespace {

namespace fs = std::filesystem;

const std::vector<OptionSpec>& convert_options() {
  static const std::vector<OptionSpec> specs = {
      {"input", 'i', true, "input (anything lvo run takes except udp://)", "PATH"},
      {"meta", 'm', true, "metadata JSON of the input (default: <input stem>.json, or the bag's metadata topic)", "JSON"},
      {"output", 'o', true, "output: *.pcap (writes *.json beside it) or *.bag", "FILE"},
      {"content", 0, true, "bag output: points (ouster-ros PointCloud2, default) or packets (packet inputs only)", "KIND"},
      {"compression", 0, true, "bag output chunks: none, bz2 or lz4 (default lz4)", "C"},
      {"format", 0, true, "input format instead of detecting it: pcap|bag|kitti|pcd|ply", "FMT"},
      {"topic", 0, true, "input bag topic (default: first PointCloud2, else first lidar packet topic)", "TOPIC"},
      {"staggered", 0, true, "input PointCloud2 columns: auto, yes, no", "MODE"},
      {"beam-rows", 0, true, "organizing KITTI/PCD/PLY clouds: rows (default kitti 64, else 128)", "N"},
      {"beam-columns", 0, true, "organizing clouds: columns (default 1024; pcap output needs 512, 1024 or 2048)", "N"},
      {"beam-fov-up", 0, true, "organizing clouds: top row elevation, deg", "DEG"},
      {"beam-fov-down", 0, true, "organizing clouds: bottom row elevation, deg", "DEG"},
      {"beam-rate", 0, true, "organizing clouds: scan rate without times.txt (default 10)", "HZ"},
      {"max-scans", 0, true, "stop after N scans (scan conversion only)", "N"},
      {"help", 'h', false, "this help", ""},
  };
  return specs;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open metadata JSON");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// One lidar packet of a packet input.
struct Packet {
  int64_t time_ns;
  std::vector<uint8_t> payload;
};

/// Packet-for-packet reader of pcaps and PacketMsg bags; nullptr from make() for other inputs.
class PacketInput {
 public:
  static std::unique_ptr<PacketInput> make(const std::string& path, const SourceOptions& o) {
    std::ifstream in(path, std::ios::binary);
    uint8_t magic[16] = {};
    in.read(reinterpret_cast<char*>(magic), sizeof magic);
    const auto got = static_cast<std::size_t>(in.gcount());
    auto p = std::make_unique<PacketInput>();
    if ((o.format.empty() || o.format == "pcap") && ouster::detect_capture_magic(magic, got) == ouster::CaptureMagic::Pcap) {
      p->meta_text = read_text(o.metadata_path.empty() ? default_metadata_path(path) : o.metadata_path);
      p->pcap = std::make_unique<ouster::PcapFile>(path);
    } else if ((o.format.empty() || o.format == "bag") && rosbag::has_bag_magic(magic, got)) {
      p->bag = std::make_unique<rosbag::BagReader>(path);
      const auto topic = sources::choose_bag_topic(*p->bag, o.topic);
      if (topic.type != rosbag::kPacketMsgType) return nullptr;
      if (!o.metadata_path.empty()) p->meta_text = read_text(o.metadata_path);
      else if (auto t = sources::read_bag_metadata(*p->bag)) p->meta_text = *t;
      else throw InputError(path + ": packet bag without a metadata topic; give the JSON with -m");
      p->bag->select(p->bag->connections_on_topic(topic.topic));
    } else {
      return nullptr;
    }
    p->sensor = ouster::parse_metadata_text(p->meta_text, path + " metadata");
    p->packet_bytes = ouster::make_packet_format(p->sensor).packet_bytes();
    return p;
  }
  std::optional<Packet> next() {
    while (true) {
      if (pcap) {
        auto d = pcap->next_udp();
        if (!d) return std::nullopt;
        if (sensor.udp_port_lidar != 0 && d->dst_port != sensor.udp_port_lidar) continue;
        if (d->payload.size() != packet_bytes) continue;
        return Packet{d->timestamp_ns, std::move(d->payload)};
      }
      auto m = bag->next();
      if (!m) return std::nullopt;
      const auto buf = rosbag::decode_packet_msg(m->data, bag->path() + ": packet message");
      if (buf.size() < packet_bytes) continue;
      return Packet{static_cast<int64_t>(m->time.ns()), {buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(packet_bytes)}};
    }
  }
  std::string meta_text;
  SensorInfo sensor;
  std::size_t packet_bytes = 0;
  std::unique_ptr<ouster::PcapFile> pcap;
  std::unique_ptr<rosbag::BagReader> bag;
};

void write_text_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) throw InputError(tmp + ": cannot write");
  }
  fs::rename(tmp, path);
}

/// Removes a temporary output unless the conversion finished (never leave half a file behind).
struct TempFileGuard {
  std::string path;
  bool done = false;
  ~TempFileGuard() {
    std::error_code ec;
    if (!done) fs::remove(path, ec);
  }
};

struct BagOut {
  rosbag::BagWriter writer;
  uint32_t data_conn = 0, meta_conn = 0;
  bool meta_written = false;
  BagOut(const std::string& path, rosbag::Compression c, bool packets)
      : writer(path, c) {
    meta_conn = writer.add_connection("/ouster/metadata", std::string(rosbag::kStringType), std::string(rosbag::kStringMd5),
                                      std::string(rosbag::message_definition(rosbag::kStringType)), true);
    const std::string_view type = packets ? rosbag::kPacketMsgType : rosbag::kPointCloud2Type;
    const std::string_view md5 = packets ? rosbag::kPacketMsgMd5 : rosbag::kPointCloud2Md5;
    data_conn = writer.add_connection(packets ? "/ouster/lidar_packets" : "/ouster/points", std::string(type),
                                      std::string(md5), std::string(rosbag::message_definition(type)));
  }
  void write(int64_t time_ns, std::string_view message, const std::string& meta) {
    const auto t = rosbag::RosTime::from_ns(static_cast<uint64_t>(std::max<int64_t>(0, time_ns)));
    if (!meta_written) writer.write(meta_conn, t, rosbag::encode_string_msg(meta));
    meta_written = true;
    writer.write(data_conn, t, message);
  }
};

}  // namespace

int cmd_convert(const std::vector<std::string>& argv) {
  const Args args(argv, convert_options());
  if (args.has("help")) {
    std::printf("usage: lvo convert -i INPUT [-m META.json] -o OUT.pcap|OUT.bag [--content points|packets] "
                "[--compression none|bz2|lz4]\n\n%s",
                format_options(convert_options()).c_str());
    return 0;
  }
  if (!args.positionals().empty()) throw UsageError{"unexpected argument '" + args.positionals().front() + "'"};
  const std::string input = args.require("input"), output = args.require("output");
  SourceOptions so;
  so.metadata_path = args.get("meta").value_or("");
  so.format = args.get("format").value_or("");
  so.topic = args.get("topic").value_or("");
  so.staggered = args.get("staggered").value_or("auto");
  so.beam_model.rows = static_cast<int>(args.get_int("beam-rows", 0));
  so.beam_model.columns = static_cast<int>(args.get_int("beam-columns", 0));
  so.beam_model.fov_up_deg = args.get_double("beam-fov-up", so.beam_model.fov_up_deg);
  so.beam_model.fov_down_deg = args.get_double("beam-fov-down", so.beam_model.fov_down_deg);
  so.beam_model.frame_rate_hz = args.get_double("beam-rate", 0.0);
  if (input.rfind("udp://", 0) == 0) throw UsageError{"convert reads recordings; record a live sensor with `lvo run` instead"};
  const std::string ext = fs::path(output).extension().string();
  if (ext != ".pcap" && ext != ".bag") throw UsageError{"--output must end in .pcap or .bag"};
  const std::string content = args.get("content").value_or("points");
  if (content != "points" && content != "packets") throw UsageError{"--content must be points or packets"};
  rosbag::Compression compression = rosbag::Compression::Lz4;
  if (!rosbag::compression_from_string(args.get("compression").value_or("lz4"), compression))
    throw UsageError{"--compression must be none, bz2 or lz4"};
  const auto max_scans = static_cast<uint64_t>(std::max(0LL, args.get_int("max-scans", 0)));

  auto packets = PacketInput::make(input, so);
  const bool packet_copy = packets && (ext == ".pcap" || content == "packets");
  if (ext == ".bag" && content == "packets" && !packets)
    throw UsageError{"--content packets needs a packet input (pcap or a PacketMsg bag)"};
  uint64_t written = 0;
  if (packet_copy) {
    if (ext == ".pcap") {
      TempFileGuard guard{output + ".tmp"};
      ouster::PcapWriter pcap(output + ".tmp");
      const auto port = static_cast<uint16_t>(packets->sensor.udp_port_lidar ? packets->sensor.udp_port_lidar : 7502);
      while (auto p = packets->next()) pcap.write_udp(p->time_ns, port, port, p->payload), ++written;
      pcap.close();
      fs::rename(output + ".tmp", output);
      guard.done = true;
      write_text_atomically(default_metadata_path(output), packets->meta_text);
    } else {
      BagOut bag(output, compression, true);
      while (auto p = packets->next()) bag.write(p->time_ns, rosbag::encode_packet_msg(p->payload), packets->meta_text), ++written;
      bag.writer.close();
    }
    spdlog::info("convert: {} lidar packets -> {}", written, output);
    std::printf("%s\n", output.c_str());
    return 0;
  }
  packets.reset();

  auto source = open_scan_source(input, so);
  spdlog::info("convert: input {}", source->describe());
  std::unique_ptr<ouster::PcapWriter> pcap;
  std::unique_ptr<BagOut> bag;
  TempFileGuard guard{output + ".tmp", ext != ".pcap"};
  if (ext == ".pcap") pcap = std::make_unique<ouster::PcapWriter>(output + ".tmp");
  else bag = std::make_unique<BagOut>(output, compression, false);
  std::string meta;
  std::optional<ouster::PacketFormat> format;
  while (max_scans == 0 || written < max_scans) {
    auto scan = source->next();
    if (!scan) break;
    const SensorInfo& sensor = *scan->sensor;
    if (meta.empty()) meta = sources::sensor_metadata_json(sensor);
    if (bag) {
      bag->write(scan->timestamp_ns(), rosbag::encode_point_cloud2(sources::make_ouster_cloud(*scan)), meta);
    } else {
      if (!format) {
        int columns = 0;
        double rate = 0;
        // The JSON written beside the pcap must name a real lidar_mode for readers to accept it.
        if (!ouster::parse_lidar_mode(sensor.lidar_mode, columns, rate) || columns != sensor.columns_per_frame)
          throw UsageError{"a pcap needs an Ouster lidar mode (512, 1024 or 2048 columns at 10/20 Hz, 4096x5); the input has " +
                           sensor.lidar_mode + " (set --beam-columns/--beam-rate)"};
        format = ouster::make_packet_format(sensor);
      }
      ouster::RawFrame raw = sources::scan_to_raw_frame(*scan, sensor);
      ouster::quantize_to_format(raw, *format);
      const auto port = static_cast<uint16_t>(sensor.udp_port_lidar ? sensor.udp_port_lidar : 7502);
      const auto payloads = ouster::encode_frame(raw, *format, {sensor.initialization_id, 0, 1});
      for (std::size_t p = 0; p < payloads.size(); ++p)
        pcap->write_udp(static_cast<int64_t>(raw.timestamp_ns[p * static_cast<std::size_t>(format->columns_per_packet)]), port,
                        port, payloads[p]);
    }
    ++written;
  }
  if (written == 0) throw InputError(input + ": no complete scan to convert");
  if (bag) bag->writer.close();
  if (pcap) {
    pcap->close();
    fs::rename(output + ".tmp", output);
    guard.done = true;
    write_text_atomically(default_metadata_path(output), meta);
  }
  spdlog::info("convert: {} scans -> {}", written, output);
  std::printf("%s\n", output.c_str());
  return 0;
}

}  // namespace lvo::cli

LVO_REGISTER_COMMAND("convert", lvo::cli::cmd_convert,
                     "convert any input to an Ouster pcap (+ JSON) or a ROS1 bag (ouster-ros PointCloud2 or packets)");
