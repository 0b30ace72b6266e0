#include "lvo/sim/recording.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <spdlog/spdlog.h>

#include "lvo/errors.hpp"
#include "lvo/ouster/metadata_json.hpp"
#include "lvo/ouster/packet_encoder.hpp"
#include "lvo/ouster/pcap_writer.hpp"
#include "lvo/pose_time.hpp"
#include "lvo/runner/trajectory_writers.hpp"
#include "lvo/sim/rounded_path.hpp"
#include "lvo/sim/sensor_metadata.hpp"

namespace fs = std::filesystem;

namespace lvo::sim {

namespace {

constexpr int kSimVersion = 2;  // bump when the same parameters would give different data (2: GT at pose times)
// Host capture clock: a fixed date, so a recording is reproducible byte for byte.
constexpr int64_t kCaptureEpoch_ns = 1'717'200'000'000'000'000;
constexpr int64_t kPacketLatency_ns = 60'000;  // sensor -> host

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

uint64_t serial_number(const std::string& prod_sn) {
  uint64_t v = 0;
  for (const char c : prod_sn) {
    if (c < '0' || c > '9') return 0;  // not numeric: the header field stays 0
    v = v * 10 + static_cast<uint64_t>(c - '0');
  }
  return v & ((uint64_t{1} << 40) - 1);
}

void write_text_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".part";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out.flush()) throw InputError(tmp + ": write failed");
  }
  fs::rename(tmp, path);
}

/// GT lines in lvo run's convention: pose relative to the first scan's, at each scan's pose time.
class GroundTruthWriter {
 public:
  GroundTruthWriter(const RecordingFiles& f, double pose_time_fraction)
      : tum_(f.gt_tum + ".part"), kitti_(f.gt_kitti + ".part") {
    tum_ << "# timestamp tx ty tz qx qy qz qw  (lidarvo sim ground truth: os_sensor pose in the first scan's frame, "
            "at each scan's pose time: column-0 time + "
         << pose_time_fraction << " of its sweep, lvo/pose_time.hpp)\n";
  }
  void add(double t_s, const Eigen::Isometry3d& T_world_sensor) {
    if (!have_first_) {
      T_first_world_ = T_world_sensor.inverse();
      have_first_ = true;
    } else {
      path_m_ += (T_world_sensor.translation() - last_.translation()).norm();
    }
    last_ = T_world_sensor;
    const Eigen::Matrix4d T = (T_first_world_ * T_world_sensor).matrix();
    tum_ << tum_line(t_s, T) << '\n';
    kitti_ << kitti_line(T) << '\n';
  }
  void close(const RecordingFiles& f) {
    for (auto* out : {&tum_, &kitti_})
      if (!out->flush()) throw InputError(f.gt_tum + ": write failed");
    tum_.close();
    kitti_.close();
  }
  double path_length_m() const { return path_m_; }

 private:
  std::ofstream tum_, kitti_;
  Eigen::Isometry3d T_first_world_ = Eigen::Isometry3d::Identity(), last_ = Eigen::Isometry3d::Identity();
  bool have_first_ = false;
  double path_m_ = 0;
};

/// A JSON string body: quotes, backslashes and control characters replaced.
std::string json_safe(std::string text) {
  for (char& c : text)
    if (c == '"' || c == '\\' || static_cast<unsigned char>(c) < 0x20) c = '_';
  return text;
}

std::string manifest_json(const std::string& parameters, bool noise, const SimSummary& s) {
  std::ostringstream j;
  j << "{\n  \"parameters\": \"" << json_safe(parameters) << "\",\n"
    << "  \"scans\": " << s.scans << ",\n"
    << "  \"profile\": \"" << to_string(s.sensor.udp_profile) << "\",\n"
    << "  \"sensor\": \"" << s.sensor.prod_line << " " << s.sensor.columns_per_frame << "x" << s.sensor.pixels_per_column
    << "\",\n  \"noise\": " << (noise ? "true" : "false") << ",\n"
    << "  \"packets\": " << s.packets << ",\n"
    << "  \"return_fraction\": " << s.return_fraction << ",\n  \"gt_path_length_m\": " << s.path_length_m << ",\n"
    << "  \"seconds\": " << s.seconds_total << "\n}\n";
  return j.str();
}

/// The loop is timed to close in the recording's duration: say so when that is not a walk.
void warn_about_loop_pace(const Scene& scene, double duration_s, double fps) {
  const double length_m = RoundedPath(scene.paths.loop, true, scene.paths.corner_radius_m).length_m();
  const double speed = length_m / duration_s;
  if (speed < 0.6 || speed > 2.0)
    spdlog::warn("loop: {:.0f} m in {:.1f} s is {:.2f} m/s; at walking pace ({:.1f} m/s) it takes --scans {:.0f}",
                 length_m, duration_s, speed, nominal_walk_speed_mps(), std::ceil(length_m / nominal_walk_speed_mps() * fps));
}

}  // namespace

RecordingFiles recording_files(const std::string& dir) {
  const fs::path d(dir);
  return {(d / "scan.pcap").string(), (d / "scan.json").string(), (d / "gt.tum").string(), (d / "gt.kitti").string(),
          (d / "sim.json").string()};
}

SensorInfo recording_sensor(const SimOptions& o) {
  SensorInfo s = o.metadata_path.empty() ? nominal_os1_128() : ouster::parse_metadata_file(o.metadata_path);
  if (o.profile) s.udp_profile = *o.profile;
  if (s.columns_per_frame % s.columns_per_packet != 0)
    throw InputError(s.source_path + ": columns_per_frame " + std::to_string(s.columns_per_frame) +
                     " is not a multiple of columns_per_packet " + std::to_string(s.columns_per_packet));
  if (s.initialization_id == 0) s.initialization_id = 0x5A1D05;  // a running sensor always has one
  (void)ouster::make_packet_format(s);  // throws for layouts a UDP packet cannot carry
  return s;
}

std::string recording_parameters(const SimOptions& o) {
  std::ostringstream p;
  p << "lidarvo-sim v" << kSimVersion << " scene=" << to_string(o.scene) << " trajectory=" << to_string(o.trajectory)
    << " scans=" << o.scans << " seed=" << o.seed << " profile=" << (o.profile ? to_string(*o.profile) : "default")
    << " meta=" << (o.metadata_path.empty() ? "nominal-OS-1-128" : fs::absolute(o.metadata_path).string())
    << " noise=" << (o.sensor.noise ? 1 : 0) << " operator=" << (o.sensor.operator_body ? 1 : 0)
    << " ambient_rays=" << o.sensor.ambient_rays << " sweep_motion=" << (o.sensor.motion_during_sweep ? 1 : 0)
    << " pose_time_fraction=" << o.sensor.pose_time_fraction;
  return json_safe(p.str());
}

bool recording_is_complete(const std::string& dir, const SimOptions& o) {
  const RecordingFiles f = recording_files(dir);
  std::error_code ec;
  for (const auto& p : {f.pcap, f.json, f.gt_tum, f.gt_kitti, f.manifest})
    if (!fs::is_regular_file(p, ec)) return false;
  std::ifstream in(f.manifest);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str().find("\"parameters\": \"" + recording_parameters(o) + "\"") != std::string::npos;
}

SimSummary write_recording(const SimOptions& o, const SimProgress& progress) {
  const auto t_start = Clock::now();
  if (o.scans == 0) throw InputError("lvo sim: nothing to simulate (0 scans)");
  const auto sensor = std::make_shared<const SensorInfo>(recording_sensor(o));
  const double duration_s = static_cast<double>(o.scans) / sensor->frame_rate_hz;
  const std::unique_ptr<Scene> scene = build_scene(o.scene, o.seed);
  const Trajectory trajectory = make_trajectory(o.trajectory, *scene, duration_s, o.seed);
  if (o.trajectory == TrajectoryKind::Loop) warn_about_loop_pace(*scene, duration_s, sensor->frame_rate_hz);
  const SensorModel model(sensor, *scene, trajectory, o.sensor, o.seed);
  const double seconds_scene = seconds_since(t_start);
  SimSummary s = write_simulated_recording(model, o.scans, o.output_dir, recording_parameters(o), progress);
  s.seconds_scene = seconds_scene;
  s.seconds_total += seconds_scene;
  return s;
}

SimSummary write_simulated_recording(const SensorModel& model, uint64_t scans, const std::string& dir,
                                     const std::string& parameters, const SimProgress& progress) {
  const auto t_start = Clock::now();
  if (scans == 0) throw InputError("lvo sim: nothing to simulate (0 scans)");
  const SensorInfo& sensor = model.sensor();
  SimSummary s;
  s.sensor = sensor;
  s.scans = scans;
  s.duration_s = static_cast<double>(scans) / sensor.frame_rate_hz;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create output folder: " + ec.message());
  s.files = recording_files(dir);
  fs::remove(s.files.manifest, ec);  // the folder is incomplete from now until the end
  write_text_atomically(s.files.json, metadata_json(sensor, "lidarvo sim: " + parameters));

  ouster::PcapWriter pcap(s.files.pcap + ".part");
  GroundTruthWriter gt(s.files, model.options().pose_time_fraction);
  const ouster::PacketIdentity identity{sensor.initialization_id, serial_number(sensor.prod_sn), 1};
  const int cpp = sensor.columns_per_packet;
  // Port 0 in metadata means "not recorded"; the packets still need a port.
  const auto port = static_cast<uint16_t>(sensor.udp_port_lidar != 0 ? sensor.udp_port_lidar : 7502);
  const uint64_t t0_ns = model.options().start_timestamp_ns;
  uint64_t returns = 0, pixels = 0;
  for (uint64_t k = 0; k < scans; ++k) {
    const auto t_frame = Clock::now();
    const ouster::RawFrame frame = model.simulate_frame(k);
    s.seconds_sensor += seconds_since(t_frame);
    for (const uint32_t r : frame.range_mm) returns += r > 0 ? 1 : 0;
    pixels += frame.range_mm.size();
    const auto packets = ouster::encode_frame(frame, model.format(), identity);
    for (std::size_t p = 0; p < packets.size(); ++p) {
      // A packet leaves the sensor once its last column is measured.
      const uint64_t last_ts = frame.timestamp_ns[(p + 1) * static_cast<std::size_t>(cpp) - 1];
      const int64_t capture_ns = kCaptureEpoch_ns + static_cast<int64_t>(last_ts - t0_ns) + kPacketLatency_ns;
      pcap.write_udp(capture_ns, port, port, packets[p]);
    }
    s.packets += packets.size();
    // Without motion during the sweep every column is fired from the column-0 pose: that is
    // the scan's pose, whatever time it is stamped with.
    const auto last_ns = std::max_element(frame.timestamp_ns.begin(), frame.timestamp_ns.end());
    const int64_t t_pose_ns = pose_time_ns(static_cast<int64_t>(frame.timestamp_ns[0]), static_cast<int64_t>(*last_ns),
                                           model.options().pose_time_fraction);
    const uint64_t t_fired_ns = model.options().motion_during_sweep ? static_cast<uint64_t>(t_pose_ns) : frame.timestamp_ns[0];
    gt.add(static_cast<double>(t_pose_ns) * 1e-9, model.T_world_sensor(t_fired_ns));
    if (progress) progress(k + 1, scans);
  }
  pcap.close();
  gt.close(s.files);
  fs::rename(s.files.pcap + ".part", s.files.pcap);
  fs::rename(s.files.gt_tum + ".part", s.files.gt_tum);
  fs::rename(s.files.gt_kitti + ".part", s.files.gt_kitti);
  s.return_fraction = pixels ? static_cast<double>(returns) / static_cast<double>(pixels) : 0.0;
  s.path_length_m = gt.path_length_m();
  s.seconds_total = seconds_since(t_start);
  write_text_atomically(s.files.manifest, manifest_json(parameters, model.options().noise, s));
  return s;
}

}  // namespace lvo::sim
