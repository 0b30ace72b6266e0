#include "lvo/map/voxel_map.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "lvo/errors.hpp"

namespace lvo {

namespace {

// Voxel indices are packed as 3 x 21 bits (offset to be non-negative): +-1M voxels per axis,
// i.e. +-100 km at 0.1 m. Points beyond are clamped into the border voxels rather than aliased.
constexpr int64_t kIndexBits = 21;
constexpr int64_t kIndexOffset = int64_t{1} << (kIndexBits - 1);
constexpr int64_t kIndexMax = (int64_t{1} << kIndexBits) - 1;

uint64_t pack_index(double v, double voxel_size_m) {
  const double cell = std::floor(v / voxel_size_m) + static_cast<double>(kIndexOffset);
  const double clamped = std::min(std::max(cell, 0.0), static_cast<double>(kIndexMax));
  return static_cast<uint64_t>(clamped);
}

/// The channel a map point's intensity comes from, in order of preference.
struct IntensitySource {
  const std::vector<uint16_t>* values = nullptr;
  const char* name = "none";
};
IntensitySource intensity_source(const LidarScan& scan) {
  if (scan.has_signal()) return {&scan.signal, "signal"};
  if (scan.has_reflectivity()) return {&scan.reflectivity, "reflectivity"};
  if (scan.has_near_ir()) return {&scan.near_ir, "near_ir"};
  return {};
}

}  // namespace

VoxelMap::VoxelMap(double voxel_size_m, size_t max_points) : voxel_size_m_(voxel_size_m), max_points_(max_points) {
  if (!(voxel_size_m > 0) || !std::isfinite(voxel_size_m))
    throw ConfigError("map: voxel size must be a positive number of metres, got " + std::to_string(voxel_size_m));
  if (max_points == 0) throw ConfigError("map: the point budget (max_points) must be at least 1");
}

void VoxelMap::set_range_limits_m(double min_range_m, double max_range_m) {
  if (!(min_range_m >= 0) || !(max_range_m > min_range_m))
    throw ConfigError("map: range limits need 0 <= min < max, got " + std::to_string(min_range_m) + ", " +
                      std::to_string(max_range_m));
  min_range_m_ = min_range_m;
  max_range_m_ = max_range_m;
}

uint64_t VoxelMap::key_of(float x, float y, float z) const {
  return (pack_index(x, voxel_size_m_) << (2 * kIndexBits)) | (pack_index(y, voxel_size_m_) << kIndexBits) |
         pack_index(z, voxel_size_m_);
}

void VoxelMap::add_points(float x, float y, float z, float intensity, uint32_t count) {
  Voxel& v = voxels_[key_of(x, y, z)];
  v.count += count;
  const float w = static_cast<float>(count) / static_cast<float>(v.count);  // weight of the new points
  v.x += w * (x - v.x);
  v.y += w * (y - v.y);
  v.z += w * (z - v.z);
  v.intensity += w * (intensity - v.intensity);
}

void VoxelMap::insert(const LidarScan& scan, const Eigen::Matrix4d& T_world_sensor) {
  const size_t n = static_cast<size_t>(scan.height) * static_cast<size_t>(scan.width);
  if (scan.xyz_m.size() != 3 * n || scan.valid.size() != n || scan.range_m.size() != n)
    throw InputError("map: scan " + std::to_string(scan.scan_index) + " has inconsistent channel sizes");
  const IntensitySource source = intensity_source(scan);
  const std::vector<uint16_t>* intensity = source.values && source.values->size() == n ? source.values : nullptr;
  intensity_channel_ = intensity ? source.name : "none";
  const Eigen::Matrix3f R = T_world_sensor.topLeftCorner<3, 3>().cast<float>();
  const Eigen::Vector3f t = T_world_sensor.topRightCorner<3, 1>().cast<float>();
  for (size_t i = 0; i < n; ++i) {
    if (!scan.valid[i] || scan.range_m[i] < min_range_m_ || scan.range_m[i] > max_range_m_) continue;
    const Eigen::Vector3f p = R * Eigen::Vector3f(scan.xyz_m[3 * i], scan.xyz_m[3 * i + 1], scan.xyz_m[3 * i + 2]) + t;
    add_points(p.x(), p.y(), p.z(), intensity ? static_cast<float>((*intensity)[i]) : 0.0f, 1);
  }
  ++scans_inserted_;
  coarsen_until_within_budget();
}

void VoxelMap::coarsen_until_within_budget() {
  while (voxels_.size() > max_points_) {
    voxel_size_m_ *= 2.0;
    std::unordered_map<uint64_t, Voxel> fine;
    fine.swap(voxels_);
    voxels_.reserve(fine.size() / 4);
    // Re-binning each centroid with its weight: the coarse centroid is the mean of all its points.
    for (const auto& [key, v] : fine) add_points(v.x, v.y, v.z, v.intensity, v.count);
  }
}

void VoxelMap::write_ply(const std::string& path) const {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw InputError(path + ": cannot create PLY file: " + std::strerror(errno));
  char header[512];
  std::snprintf(header, sizeof(header),
                "ply\nformat binary_little_endian 1.0\ncomment lidarvo voxel map: one centroid per voxel\n"
                "comment voxel_size_m %.6g\ncomment intensity_channel %s\ncomment scans %zu\n"
                "element vertex %zu\nproperty float x\nproperty float y\nproperty float z\n"
                "property float intensity\nend_header\n",
                voxel_size_m_, intensity_channel_, scans_inserted_, voxels_.size());
  std::vector<float> body;
  body.reserve(voxels_.size() * 4);
  for (const auto& [key, v] : voxels_) body.insert(body.end(), {v.x, v.y, v.z, v.intensity});
  static_assert(sizeof(float) == 4, "PLY float is 4 bytes");
  const uint16_t probe = 1;
  unsigned char first_byte = 0;
  std::memcpy(&first_byte, &probe, 1);
  if (first_byte != 1) {  // big-endian host: the file says little-endian
    for (float& value : body) {
      unsigned char b[4];
      std::memcpy(b, &value, 4);
      std::swap(b[0], b[3]);
      std::swap(b[1], b[2]);
      std::memcpy(&value, b, 4);
    }
  }
  const size_t header_len = std::strlen(header);
  const bool ok = std::fwrite(header, 1, header_len, f) == header_len &&
                  std::fwrite(body.data(), sizeof(float), body.size(), f) == body.size();
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) throw InputError(path + ": write failed: " + std::strerror(errno));
}

}  // namespace lvo
