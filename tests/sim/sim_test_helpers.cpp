#include "sim_test_helpers.hpp"

#include <cstdlib>
#include <sys/wait.h>

#include "lvo/ouster/metadata_json.hpp"
#include "lvo/ouster/pcap_scan_source.hpp"
#include "lvo/sim/sensor_metadata.hpp"
#include "support/test_data.hpp"

namespace lvo::sim::test {

std::unique_ptr<Scene> room_scene(const RoomPlanes& p, double albedo, bool with_ceiling) {
  auto scene = std::make_unique<Scene>();
  const uint16_t m = scene->add_material(material::uniform(albedo));
  const double t = 0.5;
  const Eigen::Vector3d lo(p.x_min - t, p.y_min - t, p.floor_z - t), hi(p.x_max + t, p.y_max + t, p.ceiling_z + t);
  scene->add(make_box_between(lo, {hi.x(), hi.y(), p.floor_z}, m));
  if (with_ceiling) scene->add(make_box_between({lo.x(), lo.y(), p.ceiling_z}, hi, m));
  scene->add(make_box_between(lo, {p.x_min, hi.y(), hi.z()}, m));
  scene->add(make_box_between({p.x_max, lo.y(), lo.z()}, hi, m));
  scene->add(make_box_between(lo, {hi.x(), p.y_min, hi.z()}, m));
  scene->add(make_box_between({lo.x(), p.y_max, lo.z()}, hi, m));
  scene->build_acceleration(1.0);
  return scene;
}

std::shared_ptr<const SensorInfo> nominal_sensor(UdpProfile profile) {
  SensorInfo s = nominal_os1_128();
  s.udp_profile = profile;
  return std::make_shared<const SensorInfo>(s);
}

std::vector<ouster::RawFrame> read_raw_frames(const std::filesystem::path& pcap, const std::filesystem::path& json) {
  auto sensor = std::make_shared<const SensorInfo>(ouster::parse_metadata_file(json.string()));
  ouster::PcapScanSource source(pcap.string(), sensor, SourceOptions{});
  std::vector<ouster::RawFrame> frames;
  while (auto f = source.next_raw()) frames.push_back(std::move(*f));
  return frames;
}

std::vector<LidarScan> read_scans(const std::filesystem::path& pcap, const std::filesystem::path& json) {
  auto sensor = std::make_shared<const SensorInfo>(ouster::parse_metadata_file(json.string()));
  ouster::PcapScanSource source(pcap.string(), sensor, SourceOptions{});
  std::vector<LidarScan> scans;
  while (auto s = source.next()) scans.push_back(std::move(*s));
  return scans;
}

namespace {

/// Appends `text` to `cmd` in single quotes for the shell (built with += only: GCC 12 reports
/// false -Wrestrict warnings for chains of string concatenations).
void append_quoted(std::string& cmd, const std::string& text) {
  cmd += " '";
  for (const char c : text) {
    if (c == '\'') cmd += "'\\''";
    else cmd += c;
  }
  cmd += '\'';
}

}  // namespace

int run_lvo(const std::vector<std::string>& args, const std::string& log_path) {
  std::string cmd;
  append_quoted(cmd, lvo::test::lvo_executable().string());
  for (const std::string& a : args) append_quoted(cmd, a);
  if (log_path.empty()) {
    cmd += " >/dev/null 2>&1";
  } else {
    cmd += " >";
    append_quoted(cmd, log_path);
    cmd += " 2>&1";
  }
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

Eigen::Isometry3d pose(double x, double y, double z, double yaw_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

}  // namespace lvo::sim::test
