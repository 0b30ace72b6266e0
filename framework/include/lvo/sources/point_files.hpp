#pragma once
// Readers of single unorganized point-cloud files: KITTI velodyne .bin (float32 x, y, z,
// reflectance), PCD (ascii / binary) and PLY (ascii / binary_little_endian, vertex element).
// Every count is checked against the file size; errors name the file and what was expected.
#include <cstdint>
#include <string>
#include <vector>

namespace lvo::sources {

struct PointSet {
  std::vector<float> xyz;           ///< 3 per point, metres
  std::vector<float> signal;        ///< per point "intensity"/"signal", or empty
  std::vector<float> reflectivity;  ///< per point (KITTI reflectance 0..1 is scaled to 0..255), or empty
  std::vector<float> near_ir;       ///< per point "ambient"/"near_ir"/"noise", or empty
  std::vector<int> ring;            ///< per point beam index, or empty
  std::size_t size() const { return xyz.size() / 3; }
};

PointSet read_kitti_bin(const std::string& path);
PointSet read_pcd(const std::string& path);
PointSet read_ply(const std::string& path);

}  // namespace lvo::sources
