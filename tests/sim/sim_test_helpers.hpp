#pragma once
// Shared fixtures of the simulator tests: a room of known planes, the nominal sensor in a chosen
// profile, and reading a recording back through the real pcap reader.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "lvo/lidar_scan.hpp"
#include "lvo/ouster/raw_frame.hpp"
#include "lvo/sensor_info.hpp"
#include "lvo/sim/scene.hpp"

namespace lvo::sim::test {

/// Inner faces of the room's six walls (metres): floor, ceiling, and x/y walls.
struct RoomPlanes {
  double floor_z = -1.5, ceiling_z = 1.3, x_min = -3.5, x_max = 4.5, y_min = -5.0, y_max = 3.0;
};

/// A closed room of 0.5 m thick walls with uniform albedo (no texture); `with_ceiling` false
/// leaves it open to the sky.
std::unique_ptr<Scene> room_scene(const RoomPlanes& planes, double albedo, bool with_ceiling = true);

/// Nominal OS-1-128 in `profile`.
std::shared_ptr<const SensorInfo> nominal_sensor(UdpProfile profile = UdpProfile::Rng19Rfl8Sig16Nir16);

/// Every complete frame of a recording, staggered, as the reader assembles them.
std::vector<ouster::RawFrame> read_raw_frames(const std::filesystem::path& pcap, const std::filesystem::path& json);
/// Every scan of a recording, as `lvo run` sees them.
std::vector<LidarScan> read_scans(const std::filesystem::path& pcap, const std::filesystem::path& json);

/// Runs build/bin/lvo with the arguments (shell-quoted); returns the exit code. stdout+stderr
/// are written to `log_path` when given.
int run_lvo(const std::vector<std::string>& args, const std::string& log_path = "");

Eigen::Isometry3d pose(double x, double y, double z, double yaw_rad);

}  // namespace lvo::sim::test
