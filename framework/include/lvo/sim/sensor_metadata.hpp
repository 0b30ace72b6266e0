#pragma once
// The simulated sensor's description: a nominal OS-1-128 built from documented facts (not a
// copy of any unit's calibration file), and the nested (v3) metadata JSON a recording carries.
#include <string>

#include "lvo/sensor_info.hpp"

namespace lvo::sim {

/// Nominal OS-1-128 in 1024x10 mode: 128 beams over ~45 deg (+22.5 .. -22.5, slightly
/// non-uniform as real units are), azimuth offsets repeating ~+4.23/+1.41/-1.41/-4.23 deg,
/// pixel_shift_by_row [12, 4, -4, -12] (FW 2.5+ convention, consistent with the offsets),
/// beam origin 15.806 mm, the default lidar_to_sensor / imu_to_sensor transforms,
/// 16 columns per packet, UDP 7502/7503, RNG19_RFL8_SIG16_NIR16.
SensorInfo nominal_os1_128();

/// How well pixel_shift_by_row undoes the beams' azimuth offsets: the largest
/// |shift[u] - az[u] * W / 360 - c| over the rows, in columns, where c is the median of
/// shift - az * W / 360 (conventions differ by a global offset). Below 0.5 means destaggered
/// columns line up to within half a column. Uses per-beam angles (the first W entries per row
/// of per-pixel tables).
double destagger_misalignment_columns(const SensorInfo& sensor);

/// Nested metadata JSON (all seven sections) that lvo::ouster::parse_metadata_text reads back
/// into the same SensorInfo. `note` goes into user_data (e.g. how the recording was made).
std::string metadata_json(const SensorInfo& sensor, const std::string& note = {});

}  // namespace lvo::sim
