#pragma once
// Ouster metadata JSON (legacy flat or nested v3 dialect) -> lvo::SensorInfo, with the SDK's
// fallbacks for fields older firmware does not write (FORMATS.md 3.1).
#include <string>

#include "lvo/sensor_info.hpp"

namespace lvo::ouster {

/// Reads and parses a metadata file. Throws InputError naming the file and the offending field.
SensorInfo parse_metadata_file(const std::string& path);

/// Parses metadata text; source_name is used in error messages and stored as source_path.
SensorInfo parse_metadata_text(const std::string& json_text, const std::string& source_name);

/// Columns per frame and frame rate for a lidar_mode string such as "1024x10"; false if unknown.
bool parse_lidar_mode(const std::string& mode, int& columns_per_frame, double& frame_rate_hz);

}  // namespace lvo::ouster
