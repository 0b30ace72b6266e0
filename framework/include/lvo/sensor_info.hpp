#pragma once
// Sensor description parsed from an Ouster metadata JSON (legacy flat or nested v3 dialect).
// Field meanings and fallbacks: FORMATS.md section 3.1.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lvo {

/// The UDP lidar profiles lidarvo decodes (dual-return profiles: first return only).
enum class UdpProfile {
  Legacy,
  Rng19Rfl8Sig16Nir16,
  Rng19Rfl8Sig16Nir16Dual,
  Rng15Rfl8Nir8,
  Rng15Rfl8Nir8Dual,
};

/// Name as it appears in metadata JSON, e.g. "RNG19_RFL8_SIG16_NIR16".
const char* to_string(UdpProfile profile);
/// Which per-pixel channels a profile carries.
bool profile_has_signal(UdpProfile profile);
bool profile_has_near_ir(UdpProfile profile);
bool profile_has_reflectivity(UdpProfile profile);
/// Inverse of to_string; also accepts aliases ("RNG15_RFL8_NIR8_DUAL" for the FUSA profile).
/// nullopt for names lidarvo cannot decode.
std::optional<UdpProfile> udp_profile_from_string(std::string_view name);
/// Comma-separated list of the decodable profile names, for error messages.
std::string supported_udp_profiles();

/// Everything needed to decode packets and compute XYZ. Angles in degrees, as in the JSON;
/// transforms are row-major 4x4 with translation in millimetres, as in the JSON.
struct SensorInfo {
  std::string source_path;       ///< file it was read from (for error messages)
  std::string prod_line;         ///< e.g. "OS-1-128"
  std::string prod_sn;
  std::string fw_rev;            ///< build_rev
  std::string lidar_mode;        ///< e.g. "1024x10"
  uint32_t initialization_id = 0;
  int pixels_per_column = 0;     ///< H (beams)
  int columns_per_frame = 0;     ///< W
  int columns_per_packet = 16;
  double frame_rate_hz = 10.0;
  std::array<int, 2> column_window{0, 0};   ///< first and last valid measurement id (inclusive)
  std::vector<int> pixel_shift_by_row;      ///< H entries, destagger shift per row
  std::vector<double> beam_altitude_angles_deg;  ///< H entries
  std::vector<double> beam_azimuth_angles_deg;   ///< H entries
  double lidar_origin_to_beam_origin_mm = 0.0;
  std::array<double, 16> beam_to_lidar_transform{};    ///< row-major, mm
  std::array<double, 16> lidar_to_sensor_transform{};  ///< row-major, mm
  std::array<double, 16> imu_to_sensor_transform{};    ///< row-major, mm
  UdpProfile udp_profile = UdpProfile::Legacy;
  int udp_port_lidar = 7502;
  int udp_port_imu = 7503;

  /// Number of measurement ids inside column_window (the window may wrap past W-1 to 0).
  int column_window_size() const;
  /// True when measurement id m lies inside column_window.
  bool in_column_window(int m) const;
};

}  // namespace lvo
