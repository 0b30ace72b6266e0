// Inputs of `lvo bench`: scans decoded up front with their decode time, and the synthetic
// yaw sequence for single-scan recordings.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <Eigen/Geometry>

#include "lvo/bench/bench.hpp"
#include "lvo/errors.hpp"
#include "lvo/ouster/metadata_json.hpp"
#include "lvo/ouster/pcap_file.hpp"
#include "lvo/ouster/scan_batcher.hpp"
#include "lvo/ouster/scan_builder.hpp"
#include "lvo/ouster/xyz_lut.hpp"

namespace fs = std::filesystem;

namespace lvo::bench {

namespace {

using Clock = std::chrono::steady_clock;
constexpr size_t kMinDecodeSamples = 30;
double ms_between(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

bool is_pcap(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  uint8_t magic[4] = {0, 0, 0, 0};
  in.read(reinterpret_cast<char*>(magic), sizeof magic);
  return ouster::detect_capture_magic(magic, static_cast<size_t>(in.gcount())) == ouster::CaptureMagic::Pcap;
}

// Pcap: the file is read outside the clock; the clock covers what a live sensor would also
// cost: packets -> frame (ScanBatcher) -> destaggered scan with xyz (make_lidar_scan). A
// frame completes on the first packet of the next one, so the packet time accumulated until
// then is the frame's.
PreloadedInput preload_pcap(const std::string& path, const SourceOptions& source, uint64_t max_scans,
                            bool keep_scans = true) {
  const std::string meta = source.metadata_path.empty() ? default_metadata_path(path) : source.metadata_path;
  if (!fs::exists(meta)) throw InputError(path + ": metadata JSON not found: tried " + meta + " (name it with -m)");
  auto sensor = std::make_shared<const SensorInfo>(ouster::parse_metadata_file(meta));
  ouster::PcapFile pcap(path);
  ouster::ScanBatcher batcher(sensor, source.max_missing_column_fraction, fs::path(path).filename().string());
  const ouster::XyzLut lut = ouster::make_xyz_lut(*sensor);
  PreloadedInput out;
  out.describe = "pcap " + fs::path(path).filename().string() + " (" + to_string(sensor->udp_profile) + ", " +
                 std::to_string(sensor->columns_per_frame) + "x" + std::to_string(sensor->pixels_per_column) + ")";
  std::vector<ouster::RawFrame> ready;
  double packets_ms = 0;
  uint64_t decoded = 0;
  auto emit = [&](const ouster::RawFrame& raw) {
    const auto t0 = Clock::now();
    LidarScan scan = ouster::make_lidar_scan(raw, sensor, lut, decoded);
    out.decode_ms.push_back(packets_ms + ms_between(t0, Clock::now()));
    packets_ms = 0;
    if (keep_scans) out.scans.push_back(std::make_shared<const LidarScan>(std::move(scan)));
    ++decoded;
  };
  auto full = [&] { return max_scans != 0 && decoded >= max_scans; };
  while (!full()) {
    auto datagram = pcap.next_udp();
    if (!datagram) break;
    if (sensor->udp_port_lidar != 0 && datagram->dst_port != sensor->udp_port_lidar) continue;
    const auto t0 = Clock::now();
    batcher.add_packet(datagram->payload, ready);
    packets_ms += ms_between(t0, Clock::now());
    for (const ouster::RawFrame& raw : ready)
      if (!full()) emit(raw);
    ready.clear();
  }
  if (!full())
    if (auto last = batcher.flush()) emit(*last);
  return out;
}

// Any other input: whatever the source does per scan (reading included).
PreloadedInput preload_source(const std::string& path, const SourceOptions& source, uint64_t max_scans) {
  auto src = open_scan_source(path, source);
  PreloadedInput out;
  out.describe = src->describe();
  for (;;) {
    if (max_scans != 0 && out.scans.size() >= max_scans) break;
    const auto t0 = Clock::now();
    std::optional<LidarScan> scan = src->next();
    if (!scan) break;
    out.decode_ms.push_back(ms_between(t0, Clock::now()));
    out.scans.push_back(std::make_shared<const LidarScan>(std::move(*scan)));
  }
  return out;
}

}  // namespace

PreloadedInput preload(const std::string& input_path, const SourceOptions& source, uint64_t max_scans) {
  std::error_code ec;
  if (!fs::exists(input_path, ec)) throw InputError(input_path + ": no such file; expected a recording (" + supported_input_formats() + ")");
  const bool pcap = is_pcap(input_path);
  PreloadedInput in = pcap ? preload_pcap(input_path, source, max_scans) : preload_source(input_path, source, max_scans);
  if (in.scans.empty()) throw InputError(input_path + ": no complete scan in the input");
  if (pcap) {
    // Decode is timed in passes that do not keep their scans, so a scan's buffers are reused as
    // in a run (keeping them all would charge every decode with fresh pages), until there are
    // enough samples (a short recording is decoded several times).
    in.decode_ms.clear();
    while (in.decode_ms.size() < kMinDecodeSamples) {
      const PreloadedInput again = preload_pcap(input_path, source, max_scans, false);
      in.decode_ms.insert(in.decode_ms.end(), again.decode_ms.begin(), again.decode_ms.end());
    }
  }
  return in;
}

std::vector<std::shared_ptr<const LidarScan>> make_yaw_sequence(const LidarScan& in, int yaw_px, int count) {
  std::vector<std::shared_ptr<const LidarScan>> out;
  const int W = in.width, H = in.height;
  const double period_ns = 1e9 / (in.sensor && in.sensor->frame_rate_hz > 0 ? in.sensor->frame_rate_hz : 10.0);
  for (int step = 0; step < count; ++step) {
    const int k = ((step * yaw_px) % W + W) % W;
    LidarScan s = in;
    // Column v of the new scan shows column v - k of the original: the sensor turned by
    // -2 pi k / W about z, so its points are the original ones rotated by that angle.
    const Eigen::Matrix3f Rz =
        Eigen::AngleAxisf(static_cast<float>(-2.0 * M_PI * k / W), Eigen::Vector3f::UnitZ()).toRotationMatrix();
    for (int u = 0; u < H; ++u)
      for (int v = 0; v < W; ++v) {
        const size_t i = static_cast<size_t>(u) * W + v, j = static_cast<size_t>(u) * W + ((v - k) % W + W) % W;
        s.range_m[i] = in.range_m[j];
        s.valid[i] = in.valid[j];
        if (in.has_signal()) s.signal[i] = in.signal[j];
        if (in.has_near_ir()) s.near_ir[i] = in.near_ir[j];
        if (in.has_reflectivity()) s.reflectivity[i] = in.reflectivity[j];
        const Eigen::Vector3f p = Rz * Eigen::Vector3f(in.xyz_m[3 * j], in.xyz_m[3 * j + 1], in.xyz_m[3 * j + 2]);
        for (int a = 0; a < 3; ++a) s.xyz_m[3 * i + a] = p[a];
      }
    for (int64_t& t : s.column_timestamp_ns) t += static_cast<int64_t>(std::llround(step * period_ns));
    s.scan_index = static_cast<uint64_t>(step);
    out.push_back(std::make_shared<const LidarScan>(std::move(s)));
  }
  return out;
}

size_t scan_bytes(const LidarScan& s) {
  return s.range_m.size() * sizeof(float) + s.signal.size() * 2 + s.near_ir.size() * 2 + s.reflectivity.size() * 2 +
         s.xyz_m.size() * sizeof(float) + s.valid.size() + s.column_timestamp_ns.size() * 8 + s.column_valid.size();
}

}  // namespace lvo::bench
