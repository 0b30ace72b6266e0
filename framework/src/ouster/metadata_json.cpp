// Ouster metadata JSON parser. JSON is parsed with yaml-cpp (JSON is YAML 1.2 flow syntax).
// Both dialects are read through the same six "sections": for the legacy flat form every
// section is the root object (its keys are unique), data_format stands for lidar_data_format.
#include "lvo/ouster/metadata_json.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "lvo/errors.hpp"

namespace lvo::ouster {
namespace {

constexpr const char* kNestedKeys[] = {"sensor_info",       "beam_intrinsics", "imu_intrinsics",
                                       "lidar_intrinsics",  "config_params",   "lidar_data_format",
                                       "calibration_status"};

struct Sections {
  YAML::Node sensor_info, beam_intrinsics, imu_intrinsics, lidar_intrinsics, config_params,
      data_format;  // data_format is Undefined/non-map when absent (FW 1.13 wrote an error string)
  bool nested = false;
};

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& what) const { throw InputError(source_ + ": " + what); }

  static bool has(const YAML::Node& section, const char* key) {
    if (!section || !section.IsMap()) return false;
    const YAML::Node n = section[key];
    return n && !n.IsNull();
  }

  std::string get_string(const YAML::Node& section, const char* key, const std::string& fallback) const {
    if (!has(section, key)) return fallback;
    const YAML::Node n = section[key];
    if (!n.IsScalar()) fail(std::string(key) + " is not a string");
    return n.Scalar();
  }

  long long get_int(const YAML::Node& section, const char* key, long long fallback) const {
    if (!has(section, key)) return fallback;
    return as_int(section[key], key);
  }

  long long as_int(const YAML::Node& n, const std::string& what) const {
    double v = as_double(n, what);
    if (v != std::floor(v) || std::fabs(v) > 9.0e15) fail(what + " is not an integer (" + n.Scalar() + ")");
    return static_cast<long long>(v);
  }

  double as_double(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(what + " is not a number");
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      fail(what + " is not a number (\"" + n.Scalar() + "\")");
    }
  }

  std::vector<double> get_numbers(const YAML::Node& section, const char* key) const {
    const YAML::Node n = section[key];
    if (!n.IsSequence()) fail(std::string(key) + " is not an array of numbers");
    std::vector<double> out;
    out.reserve(n.size());
    for (std::size_t i = 0; i < n.size(); ++i)
      out.push_back(as_double(n[i], std::string(key) + "[" + std::to_string(i) + "]"));
    return out;
  }

  std::array<double, 16> get_matrix(const YAML::Node& section, const char* key,
                                     const std::array<double, 16>& fallback) const {
    if (!has(section, key)) return fallback;
    const auto v = get_numbers(section, key);
    if (v.size() != 16)
      fail(std::string(key) + " has " + std::to_string(v.size()) + " entries, expected 16 (row-major 4x4)");
    std::array<double, 16> out{};
    std::copy(v.begin(), v.end(), out.begin());
    return out;
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

Sections split_dialect(const YAML::Node& root, const Reader& rd) {
  std::vector<std::string> present, missing;
  for (const char* k : kNestedKeys) (root[k] ? present : missing).push_back(k);
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
  };
  // Sections are copy-constructed, never assigned (assigning a yaml-cpp node rebinds what it
  // refers to). Absent keys become null nodes: querying the type of an absent one throws.
  const auto child = [&root](const char* key) { return root[key] ? YAML::Node(root[key]) : YAML::Node(); };
  if (present.size() == std::size(kNestedKeys)) {
    for (const char* k : {"sensor_info", "beam_intrinsics", "imu_intrinsics", "lidar_intrinsics", "config_params"})
      if (!root[k].IsMap()) rd.fail(std::string(k) + " is not an object");
    return Sections{child("sensor_info"),   child("beam_intrinsics"),   child("imu_intrinsics"),
                    child("lidar_intrinsics"), child("config_params"), child("lidar_data_format"), true};
  }
  if (!present.empty())
    rd.fail("mixes the two metadata dialects: has nested key(s) " + join(present) + " but lacks " + join(missing) +
            "; expected either all seven nested objects or the legacy flat layout");
  return Sections{root, root, root, root, root, child("data_format"), false};
}

// FW 1.x destagger pattern: 4 distinct shifts repeated, depending on W only.
std::vector<int> gen1_pixel_shift(int width, int height) {
  const int base = 18 * width / 1024;  // 9 at 512, 18 at 1024, 36 at 2048
  std::vector<int> out(static_cast<std::size_t>(height));
  for (int i = 0; i < height; ++i) out[i] = base - (base / 3) * (i % 4);
  return out;
}

double default_beam_origin_mm(const std::string& prod_line) {
  if (prod_line.rfind("OS-DOME", 0) == 0) return 0.0;
  if (prod_line.rfind("OS-0-", 0) == 0) return 27.67;
  if (prod_line.rfind("OS-1-", 0) == 0) return 15.806;
  if (prod_line.rfind("OS-2-", 0) == 0) return 13.762;
  return 12.163;  // gen-1 OS1
}

void parse_data_format(const Sections& s, const Reader& rd, SensorInfo& info, int mode_width) {
  const YAML::Node& df = s.data_format;
  const std::string df_name = s.nested ? "lidar_data_format" : "data_format";
  if (!df.IsMap()) {  // FW 1.13 and older: fixed 64-beam layout
    if (mode_width == 0) rd.fail("has neither " + df_name + " nor a known lidar_mode; cannot tell the frame width");
    info.pixels_per_column = 64;
    info.columns_per_packet = 16;
    info.columns_per_frame = mode_width;
    info.pixel_shift_by_row = gen1_pixel_shift(mode_width, 64);
    info.udp_profile = UdpProfile::Legacy;
    info.column_window = {0, mode_width - 1};
    return;
  }
  for (const char* key : {"pixels_per_column", "columns_per_frame"})
    if (!Reader::has(df, key)) rd.fail(df_name + " lacks " + key + "; expected an integer");
  info.pixels_per_column = static_cast<int>(rd.get_int(df, "pixels_per_column", 0));
  info.columns_per_frame = static_cast<int>(rd.get_int(df, "columns_per_frame", 0));
  info.columns_per_packet = static_cast<int>(rd.get_int(df, "columns_per_packet", 16));
  const int H = info.pixels_per_column, W = info.columns_per_frame;
  if (H < 1 || H > 512) rd.fail(df_name + ".pixels_per_column = " + std::to_string(H) + ", expected 1..512");
  if (W < 16 || W > 8192) rd.fail(df_name + ".columns_per_frame = " + std::to_string(W) + ", expected 16..8192");
  if (info.columns_per_packet < 1 || info.columns_per_packet > W)
    rd.fail(df_name + ".columns_per_packet = " + std::to_string(info.columns_per_packet) +
            ", expected 1..columns_per_frame");
  // columns_per_frame wins over lidar_mode's width: it is what the packets carry.

  info.pixel_shift_by_row.assign(static_cast<std::size_t>(H), 0);
  if (Reader::has(df, "pixel_shift_by_row")) {
    const auto v = rd.get_numbers(df, "pixel_shift_by_row");
    if (static_cast<int>(v.size()) != H)
      rd.fail("pixel_shift_by_row has " + std::to_string(v.size()) + " entries, expected pixels_per_column = " +
              std::to_string(H));
    for (int i = 0; i < H; ++i) {
      if (v[i] != std::floor(v[i]) || std::fabs(v[i]) >= W) rd.fail("pixel_shift_by_row[" + std::to_string(i) + "] is not an integer in (-W, W)");
      info.pixel_shift_by_row[i] = static_cast<int>(v[i]);
    }
  }
  info.column_window = {0, W - 1};
  if (Reader::has(df, "column_window")) {
    const auto v = rd.get_numbers(df, "column_window");
    if (v.size() != 2 || v[0] < 0 || v[1] < 0 || v[0] >= W || v[1] >= W || v[0] != std::floor(v[0]) || v[1] != std::floor(v[1]))
      rd.fail("column_window must be two integer measurement ids in [0, " + std::to_string(W - 1) + "]");
    info.column_window = {static_cast<int>(v[0]), static_cast<int>(v[1])};
  }
  const std::string profile = rd.get_string(df, "udp_profile_lidar", "LEGACY");
  const auto parsed = udp_profile_from_string(profile);
  if (!parsed) rd.fail("udp_profile_lidar " + profile + " is not supported; supported: " + supported_udp_profiles());
  info.udp_profile = *parsed;
  if (Reader::has(df, "fps")) {
    const double fps = rd.as_double(df["fps"], df_name + ".fps");
    if (!(fps > 0.0 && fps <= 100.0)) rd.fail(df_name + ".fps = " + df["fps"].Scalar() + ", expected 0 < fps <= 100");
    info.frame_rate_hz = fps;
  }
}

// Gen-1 OS1-64 defaults used when the JSON has no beam tables (SDK behaviour).
void default_beam_angles(SensorInfo& info) {
  info.beam_altitude_angles_deg.resize(64);
  info.beam_azimuth_angles_deg.resize(64);
  static constexpr double kAzimuth[4] = {3.164, 1.055, -1.055, -3.164};
  for (int i = 0; i < 64; ++i) {
    info.beam_altitude_angles_deg[i] = 16.611 - 0.527 * i;
    info.beam_azimuth_angles_deg[i] = kAzimuth[i % 4];
  }
}

void parse_beams(const Sections& s, const Reader& rd, SensorInfo& info) {
  const YAML::Node& bi = s.beam_intrinsics;
  const bool has_alt = Reader::has(bi, "beam_altitude_angles"), has_az = Reader::has(bi, "beam_azimuth_angles");
  if (has_alt != has_az) rd.fail("has only one of beam_altitude_angles / beam_azimuth_angles; expected both");
  const int H = info.pixels_per_column, W = info.columns_per_frame;
  if (!has_alt) {
    if (H != 64) rd.fail("has no beam angle tables; defaults exist only for 64-beam sensors, this one has " + std::to_string(H));
    default_beam_angles(info);
  } else {
    info.beam_altitude_angles_deg = rd.get_numbers(bi, "beam_altitude_angles");
    info.beam_azimuth_angles_deg = rd.get_numbers(bi, "beam_azimuth_angles");
  }
  for (const auto* table : {&info.beam_altitude_angles_deg, &info.beam_azimuth_angles_deg}) {
    const char* name = table == &info.beam_altitude_angles_deg ? "beam_altitude_angles" : "beam_azimuth_angles";
    const std::size_t n = table->size();
    // Digital-flash sensors write one angle per pixel (H*W); spinning ones one per beam.
    if (n != static_cast<std::size_t>(H) && n != static_cast<std::size_t>(H) * static_cast<std::size_t>(W))
      rd.fail(std::string(name) + " has " + std::to_string(n) + " entries, expected pixels_per_column = " +
              std::to_string(H));
    if (std::all_of(table->begin(), table->end(), [](double a) { return a == 0.0; }))
      rd.fail(std::string(name) + " is all zeros; expected calibrated beam angles in degrees");
    for (double a : *table)
      if (!(std::fabs(a) <= 180.0)) rd.fail(std::string(name) + " has an entry outside [-180, 180] degrees");
  }
  if (info.beam_altitude_angles_deg.size() != info.beam_azimuth_angles_deg.size())
    rd.fail("beam_altitude_angles and beam_azimuth_angles differ in length");

  info.lidar_origin_to_beam_origin_mm = default_beam_origin_mm(info.prod_line);
  if (Reader::has(bi, "lidar_origin_to_beam_origin_mm"))
    info.lidar_origin_to_beam_origin_mm = rd.as_double(bi["lidar_origin_to_beam_origin_mm"], "lidar_origin_to_beam_origin_mm");
  std::array<double, 16> beam_default{1, 0, 0, info.lidar_origin_to_beam_origin_mm, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  info.beam_to_lidar_transform = rd.get_matrix(bi, "beam_to_lidar_transform", beam_default);
}

}  // namespace

bool parse_lidar_mode(const std::string& mode, int& columns_per_frame, double& frame_rate_hz) {
  static const struct {
    const char* name;
    int width;
    double fps;
  } kModes[] = {{"512x10", 512, 10}, {"512x20", 512, 20}, {"1024x10", 1024, 10},
                {"1024x20", 1024, 20}, {"2048x10", 2048, 10}, {"4096x5", 4096, 5}};
  for (const auto& m : kModes)
    if (mode == m.name) {
      columns_per_frame = m.width;
      frame_rate_hz = m.fps;
      return true;
    }
  return false;
}

SensorInfo parse_metadata_text(const std::string& json_text, const std::string& source_name) {
  const Reader rd(source_name);
  // JSON allows tabs as whitespace where YAML indentation does not; a raw tab cannot occur
  // inside a valid JSON string, so replacing all of them is safe.
  std::string text = json_text;
  std::replace(text.begin(), text.end(), '\t', ' ');
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    rd.fail(std::string("is not valid JSON (") + e.what() + "); expected an Ouster metadata object");
  }
  if (!root.IsMap()) rd.fail("is not a JSON object; expected Ouster sensor metadata");

  SensorInfo info;
  info.source_path = source_name;
  const Sections s = split_dialect(root, rd);
  info.prod_line = rd.get_string(s.sensor_info, "prod_line", "");
  info.prod_sn = rd.get_string(s.sensor_info, "prod_sn", "");
  info.fw_rev = rd.get_string(s.sensor_info, "build_rev", "");
  const long long init_id = rd.get_int(s.sensor_info, "initialization_id", 0);
  if (init_id < 0 || init_id > 0xFFFFFF) rd.fail("initialization_id is not a 24-bit unsigned integer");
  info.initialization_id = static_cast<uint32_t>(init_id);

  info.lidar_mode = rd.get_string(s.config_params, "lidar_mode", "");
  int mode_width = 0;
  double mode_fps = 10.0;
  if (!info.lidar_mode.empty() && !parse_lidar_mode(info.lidar_mode, mode_width, mode_fps))
    rd.fail("lidar_mode \"" + info.lidar_mode + "\" is unknown; expected 512x10, 512x20, 1024x10, 1024x20, 2048x10 or 4096x5");
  info.frame_rate_hz = mode_fps;
  parse_data_format(s, rd, info, mode_width);
  if (info.lidar_mode.empty())
    info.lidar_mode = std::to_string(info.columns_per_frame) + "x" + std::to_string(static_cast<int>(info.frame_rate_hz));

  const auto port = [&](const char* key, long long fallback) {
    const long long p = rd.get_int(s.config_params, key, fallback);
    if (p < 0 || p > 65535) rd.fail(std::string(key) + " = " + std::to_string(p) + ", expected 0..65535");
    return static_cast<int>(p);
  };
  info.udp_port_lidar = port("udp_port_lidar", 7502);
  info.udp_port_imu = port("udp_port_imu", 7503);

  parse_beams(s, rd, info);
  info.lidar_to_sensor_transform = rd.get_matrix(s.lidar_intrinsics, "lidar_to_sensor_transform",
                                                 {-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 36.18, 0, 0, 0, 1});
  info.imu_to_sensor_transform = rd.get_matrix(s.imu_intrinsics, "imu_to_sensor_transform",
                                               {1, 0, 0, 6.253, 0, 1, 0, -11.775, 0, 0, 1, 7.645, 0, 0, 0, 1});
  return info;
}

SensorInfo parse_metadata_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open metadata file; expected an Ouster metadata JSON");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (ss.str().size() > (64u << 20)) throw InputError(path + ": metadata file is larger than 64 MiB; expected a JSON of a few KiB");
  return parse_metadata_text(ss.str(), path);
}

}  // namespace lvo::ouster
