#pragma once
// The map of `lvo run --map map.ply`: every scan's points, moved into the world frame by the
// estimated pose, kept as ONE point per voxel (the centroid of the points that fell into it,
// with their mean intensity). Memory is bounded: whenever an insert leaves more than
// max_points voxels, the voxel size is doubled and the voxels are merged (count-weighted), as
// often as needed. Coarsening (rather than dropping the oldest voxels) keeps the whole run in
// the map, at a resolution the budget allows; voxel_size_m() and the PLY header say which.
#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>

#include <Eigen/Core>

#include "lvo/lidar_scan.hpp"

namespace lvo {

class VoxelMap {
 public:
  /// voxel_size_m > 0 and max_points >= 1, else ConfigError.
  explicit VoxelMap(double voxel_size_m, size_t max_points);

  /// Only returns with range in [min_range_m, max_range_m] are inserted (default: all valid
  /// ones). A min range keeps e.g. the operator of a handheld sensor out of the map.
  void set_range_limits_m(double min_range_m, double max_range_m);

  /// Adds the valid pixels of `scan` (xyz_m in os_sensor) at T_world_sensor. The intensity is
  /// signal if the scan has it, else reflectivity, else near-IR, else 0. Memory: at most
  /// max_points voxels after the call, plus transiently the voxels of one scan.
  void insert(const LidarScan& scan, const Eigen::Matrix4d& T_world_sensor);

  /// Binary little-endian PLY: float x, y, z [m, world frame], float intensity; the header
  /// comments give the voxel size and the intensity channel. Throws InputError on I/O failure.
  void write_ply(const std::string& path) const;

  size_t size() const { return voxels_.size(); }
  double voxel_size_m() const { return voxel_size_m_; }
  size_t max_points() const { return max_points_; }
  size_t scans_inserted() const { return scans_inserted_; }
  const char* intensity_channel() const { return intensity_channel_; }

 private:
  /// Running means (not float sums, whose rounding grows with the point count) and the count,
  /// so merging voxels is a count-weighted mean. 20 bytes per voxel plus the hash node.
  struct Voxel {
    float x = 0, y = 0, z = 0, intensity = 0;
    uint32_t count = 0;
  };
  uint64_t key_of(float x, float y, float z) const;
  /// Adds `count` points whose mean is (x, y, z, intensity).
  void add_points(float x, float y, float z, float intensity, uint32_t count);
  void coarsen_until_within_budget();

  double voxel_size_m_;
  size_t max_points_;
  double min_range_m_ = 0.0;
  double max_range_m_ = 1e30;
  size_t scans_inserted_ = 0;
  const char* intensity_channel_ = "none";
  std::unordered_map<uint64_t, Voxel> voxels_;
};

}  // namespace lvo
