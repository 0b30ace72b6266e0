#include "lvo/sources/bag_scan_source.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>

#include "lvo/errors.hpp"
#include "lvo/ouster/metadata_json.hpp"
#include "lvo/ouster/scan_builder.hpp"
#include "lvo/rosbag/ros_messages.hpp"

namespace lvo::sources {

namespace fs = std::filesystem;

namespace {

std::string topics_list(const rosbag::BagReader& bag) {
  std::string s;
  for (const auto& c : bag.connections()) s += (s.empty() ? "" : ", ") + c.topic + " (" + c.type + ")";
  return s.empty() ? "none" : s;
}

bool ends_with(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string short_name(const std::string& path) { return fs::path(path).filename().string(); }

StaggerMode stagger_mode(const std::string& s) {
  if (s.empty() || s == "auto") return StaggerMode::Auto;
  if (s == "yes" || s == "true" || s == "1" || s == "staggered") return StaggerMode::Staggered;
  if (s == "no" || s == "false" || s == "0" || s == "destaggered") return StaggerMode::Destaggered;
  throw ConfigError("--staggered: '" + s + "' is not one of auto, yes, no");
}

}  // namespace

const rosbag::Connection& choose_bag_topic(const rosbag::BagReader& bag, const std::string& requested) {
  if (!requested.empty()) {
    const auto ids = bag.connections_on_topic(requested);
    if (ids.empty()) throw InputError(bag.path() + ": no topic '" + requested + "'; the bag has: " + topics_list(bag));
    const auto* c = bag.connection(ids.front());
    if (c->type != rosbag::kPointCloud2Type && c->type != rosbag::kPacketMsgType)
      throw InputError(bag.path() + ": topic '" + requested + "' has type " + c->type + "; expected " +
                       std::string(rosbag::kPointCloud2Type) + " or " + std::string(rosbag::kPacketMsgType));
    return *c;
  }
  for (const auto& c : bag.connections())
    if (c.type == rosbag::kPointCloud2Type) return c;
  // PacketMsg carries IMU packets too: prefer lidar_packets, never an imu topic.
  for (const auto& c : bag.connections())
    if (c.type == rosbag::kPacketMsgType && c.topic.find("lidar") != std::string::npos) return c;
  for (const auto& c : bag.connections())
    if (c.type == rosbag::kPacketMsgType && c.topic.find("imu") == std::string::npos) return c;
  throw InputError(bag.path() + ": no sensor_msgs/PointCloud2 or Ouster lidar packet topic; the bag has: " + topics_list(bag));
}

std::optional<std::string> read_bag_metadata(rosbag::BagReader& bag) {
  std::vector<uint32_t> ids;
  for (const auto& c : bag.connections())
    if (c.type == rosbag::kStringType && ends_with(c.topic, "metadata")) ids.push_back(c.id);
  if (ids.empty()) return std::nullopt;
  bag.select(ids);
  auto m = bag.next();
  if (!m) return std::nullopt;
  return rosbag::decode_string_msg(m->data, bag.path() + ": metadata message");
}

std::shared_ptr<const SensorInfo> bag_sensor_info(rosbag::BagReader& bag, const SourceOptions& options) {
  if (!options.metadata_path.empty())
    return std::make_shared<const SensorInfo>(ouster::parse_metadata_file(options.metadata_path));
  if (auto text = read_bag_metadata(bag))
    return std::make_shared<const SensorInfo>(ouster::parse_metadata_text(*text, bag.path() + " (metadata topic)"));
  const std::string sidecar = default_metadata_path(bag.path());
  std::error_code ec;
  if (fs::exists(sidecar, ec)) return std::make_shared<const SensorInfo>(ouster::parse_metadata_file(sidecar));
  return nullptr;
}

BagCloudSource::BagCloudSource(std::unique_ptr<rosbag::BagReader> bag, const rosbag::Connection& topic,
                               std::shared_ptr<const SensorInfo> sensor, const SourceOptions& options)
    : bag_(std::move(bag)),
      topic_(topic.topic),
      metadata_(sensor),
      decoder_(std::move(sensor), stagger_mode(options.staggered), short_name(bag_->path()) + " " + topic.topic) {
  bag_->select(bag_->connections_on_topic(topic_));
}

std::shared_ptr<const SensorInfo> BagCloudSource::sensor() const {
  return decoder_.sensor() ? decoder_.sensor() : metadata_;
}

std::string BagCloudSource::describe() const {
  return "bag " + short_name(bag_->path()) + " " + topic_ + " (sensor_msgs/PointCloud2" +
         (bag_->indexed() ? "" : ", unindexed") + ")";
}

std::optional<LidarScan> BagCloudSource::next() {
  auto m = bag_->next();
  if (!m) return std::nullopt;
  const std::string where = bag_->path() + ": " + topic_ + " message " + std::to_string(messages_);
  const auto cloud = rosbag::decode_point_cloud2(m->data, where);
  return decoder_.decode(cloud, messages_++);
}

BagPacketSource::BagPacketSource(std::unique_ptr<rosbag::BagReader> bag, const rosbag::Connection& topic,
                                 std::shared_ptr<const SensorInfo> sensor, const SourceOptions& options)
    : bag_(std::move(bag)),
      topic_(topic.topic),
      sensor_(sensor ? std::move(sensor)
                     : throw InputError(bag_->path() + ": topic " + topic.topic +
                                        " holds lidar packets but there is no metadata: the bag has no */metadata "
                                        "topic and no -m/--meta JSON was given")),
      batcher_(sensor_, options.max_missing_column_fraction, short_name(bag_->path())),
      lut_(ouster::make_xyz_lut(*sensor_)) {
  bag_->select(bag_->connections_on_topic(topic_));
}

std::string BagPacketSource::describe() const {
  return "bag " + short_name(bag_->path()) + " " + topic_ + " (ouster_ros/PacketMsg, " + to_string(sensor_->udp_profile) +
         ", " + std::to_string(sensor_->columns_per_frame) + "x" + std::to_string(sensor_->pixels_per_column) +
         (bag_->indexed() ? "" : ", unindexed") + ")";
}

std::optional<ouster::RawFrame> BagPacketSource::next_raw() {
  const std::size_t expected = batcher_.decoder().format().packet_bytes();
  while (ready_.empty() && !at_end_) {
    auto m = bag_->next();
    if (!m) {
      at_end_ = true;
      if (auto last = batcher_.flush()) ready_.push_back(std::move(*last));
      if (batcher_.stats().packets_accepted == 0)
        spdlog::warn("{}: {}: no lidar packet decoded from {} messages (expected {}-byte {} packets{})", bag_->path(),
                     topic_, messages_, expected, to_string(sensor_->udp_profile),
                     short_packets_ ? ", some were shorter" : "");
      break;
    }
    ++messages_;
    auto buf = rosbag::decode_packet_msg(m->data, bag_->path() + ": " + topic_ + " message " + std::to_string(messages_ - 1));
    // ouster_example (<= 2022) stored packet_size + 1 bytes: accept a longer buffer, use the prefix.
    if (buf.size() < expected) {
      ++short_packets_;
      continue;
    }
    batcher_.add_packet(buf.first(expected), ready_);
  }
  if (ready_.empty()) return std::nullopt;
  ouster::RawFrame f = std::move(ready_.front());
  ready_.erase(ready_.begin());
  return f;
}

std::optional<LidarScan> BagPacketSource::next() {
  auto raw = next_raw();
  if (!raw) return std::nullopt;
  return ouster::make_lidar_scan(*raw, sensor_, lut_, scans_++);
}

std::unique_ptr<ScanSource> open_bag_source(const std::string& path, const SourceOptions& options) {
  auto bag = std::make_unique<rosbag::BagReader>(path);
  const rosbag::Connection topic = choose_bag_topic(*bag, options.topic);
  auto sensor = bag_sensor_info(*bag, options);
  if (topic.type == rosbag::kPacketMsgType) return std::make_unique<BagPacketSource>(std::move(bag), topic, sensor, options);
  return std::make_unique<BagCloudSource>(std::move(bag), topic, sensor, options);
}

}  // namespace lvo::sources
