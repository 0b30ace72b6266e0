#include "lvo/sensor_info.hpp"

namespace lvo {

namespace {
struct ProfileName {
  UdpProfile profile;
  const char* name;
};
// First entry per profile is the canonical name written by the SDK; later ones are aliases.
constexpr ProfileName kProfileNames[] = {
    {UdpProfile::Legacy, "LEGACY"},
    {UdpProfile::Rng19Rfl8Sig16Nir16, "RNG19_RFL8_SIG16_NIR16"},
    {UdpProfile::Rng19Rfl8Sig16Nir16Dual, "RNG19_RFL8_SIG16_NIR16_DUAL"},
    {UdpProfile::Rng15Rfl8Nir8, "RNG15_RFL8_NIR8"},
    {UdpProfile::Rng15Rfl8Nir8Dual, "FUSA_RNG15_RFL8_NIR8_DUAL"},
    {UdpProfile::Rng15Rfl8Nir8Dual, "RNG15_RFL8_NIR8_DUAL"},
};
}  // namespace

const char* to_string(UdpProfile profile) {
  for (const auto& entry : kProfileNames)
    if (entry.profile == profile) return entry.name;
  return "UNKNOWN";
}

std::optional<UdpProfile> udp_profile_from_string(std::string_view name) {
  for (const auto& entry : kProfileNames)
    if (name == entry.name) return entry.profile;
  return std::nullopt;
}

std::string supported_udp_profiles() {
  std::string out;
  for (const auto& entry : kProfileNames) {
    if (!out.empty()) out += ", ";
    out += entry.name;
  }
  return out;
}

bool profile_has_signal(UdpProfile profile) {
  return profile == UdpProfile::Legacy || profile == UdpProfile::Rng19Rfl8Sig16Nir16 ||
         profile == UdpProfile::Rng19Rfl8Sig16Nir16Dual;
}
bool profile_has_near_ir(UdpProfile) { return true; }
bool profile_has_reflectivity(UdpProfile) { return true; }

int SensorInfo::column_window_size() const {
  if (columns_per_frame <= 0) return 0;
  const int first = column_window[0], last = column_window[1];
  return last >= first ? last - first + 1 : columns_per_frame - first + last + 1;
}

bool SensorInfo::in_column_window(int m) const {
  const int first = column_window[0], last = column_window[1];
  return first <= last ? (m >= first && m <= last) : (m >= first || m <= last);
}

}  // namespace lvo
