// VoxelMap: one centroid per voxel, world-frame points, bounded memory, binary PLY.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "lvo/errors.hpp"
#include "lvo/map/voxel_map.hpp"
#include "support/test_data.hpp"
#include "synthetic_trajectories.hpp"

namespace lvo::test {
namespace {

/// An H x W scan whose pixel i is at `points[i]` (sensor frame) with signal 10 * i.
LidarScan scan_of(const std::vector<Eigen::Vector3f>& points, bool with_signal = true) {
  LidarScan s;
  s.height = 1;
  s.width = static_cast<int>(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    s.xyz_m.insert(s.xyz_m.end(), {points[i].x(), points[i].y(), points[i].z()});
    s.range_m.push_back(points[i].norm());
    s.valid.push_back(1);
    if (with_signal) s.signal.push_back(static_cast<uint16_t>(10 * i));
  }
  return s;
}

struct PlyFile {
  std::string header;
  std::vector<float> values;  ///< x, y, z, intensity per vertex
};

PlyFile read_ply(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string bytes = ss.str();
  const size_t end = bytes.find("end_header\n");
  EXPECT_NE(end, std::string::npos);
  PlyFile ply;
  ply.header = bytes.substr(0, end + 11);
  ply.values.resize((bytes.size() - ply.header.size()) / 4);
  std::memcpy(ply.values.data(), bytes.data() + ply.header.size(), ply.values.size() * 4);
  return ply;
}

TEST(VoxelMap, OnePointPerVoxelAtTheCentroidInTheWorldFrame) {
  VoxelMap map(1.0, 1000);
  // Two points in voxel (0,0,0) of the sensor, one in (5,0,0); the sensor is at x = 10 in the world.
  map.insert(scan_of({{0.2f, 0.2f, 0.2f}, {0.4f, 0.6f, 0.8f}, {5.5f, 0.5f, 0.5f}}), translation(10, 0, 0));
  EXPECT_EQ(map.size(), 2u);
  TempDir dir;
  const std::string path = (dir.path() / "map.ply").string();
  map.write_ply(path);
  const PlyFile ply = read_ply(path);
  EXPECT_NE(ply.header.find("format binary_little_endian 1.0"), std::string::npos);
  EXPECT_NE(ply.header.find("element vertex 2\n"), std::string::npos);
  EXPECT_NE(ply.header.find("property float intensity"), std::string::npos);
  EXPECT_NE(ply.header.find("comment intensity_channel signal"), std::string::npos);
  ASSERT_EQ(ply.values.size(), 8u);
  bool found_centroid = false;
  for (size_t v = 0; v < 2; ++v)
    if (std::abs(ply.values[4 * v] - 10.3f) < 1e-5f) {
      found_centroid = true;
      EXPECT_NEAR(ply.values[4 * v + 1], 0.4f, 1e-5f);
      EXPECT_NEAR(ply.values[4 * v + 2], 0.5f, 1e-5f);
      EXPECT_NEAR(ply.values[4 * v + 3], 5.0f, 1e-5f);  // mean of signal 0 and 10
    }
  EXPECT_TRUE(found_centroid);
}

TEST(VoxelMap, RevisitedPlacesDoNotGrowTheMap) {
  VoxelMap map(0.5, 100000);
  std::vector<Eigen::Vector3f> wall;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 10; ++j) wall.emplace_back(5.0f, -2.0f + 0.1f * i, 0.1f * j);
  map.insert(scan_of(wall), Eigen::Matrix4d::Identity());
  const size_t once = map.size();
  map.insert(scan_of(wall), Eigen::Matrix4d::Identity());
  EXPECT_EQ(map.size(), once);
  EXPECT_EQ(map.scans_inserted(), 2u);
}

TEST(VoxelMap, MemoryIsBoundedByCoarsening) {
  VoxelMap map(0.1, 500);
  std::vector<Eigen::Vector3f> grid;
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 50; ++j) grid.emplace_back(0.1f * i + 0.05f, 0.1f * j + 0.05f, 0.05f);  // 2500 voxels of 0.1 m
  for (int k = 0; k < 5; ++k) {
    map.insert(scan_of(grid), translation(10.0 * k, 0, 0));
    EXPECT_LE(map.size(), 500u) << k;
  }
  EXPECT_GE(map.voxel_size_m(), 0.4);  // doubled at least twice
  TempDir dir;
  const std::string path = (dir.path() / "map.ply").string();
  map.write_ply(path);
  const PlyFile ply = read_ply(path);
  EXPECT_EQ(ply.values.size(), 4 * map.size());
  // The whole run is still covered: points from the first and the last scan's area.
  float min_x = 1e9f, max_x = -1e9f;
  for (size_t v = 0; v < map.size(); ++v) {
    min_x = std::min(min_x, ply.values[4 * v]);
    max_x = std::max(max_x, ply.values[4 * v]);
  }
  EXPECT_LT(min_x, 1.0f);
  EXPECT_GT(max_x, 44.0f);
}

TEST(VoxelMap, RangeLimitsAndIntensityFallback) {
  VoxelMap map(0.1, 1000);
  map.set_range_limits_m(1.0, 50.0);
  LidarScan s = scan_of({{0.5f, 0, 0}, {2.0f, 0, 0}, {80.0f, 0, 0}}, false);
  s.reflectivity = {7, 8, 9};
  map.insert(s, Eigen::Matrix4d::Identity());
  EXPECT_EQ(map.size(), 1u);  // only the 2 m point
  EXPECT_STREQ(map.intensity_channel(), "reflectivity");
  EXPECT_THROW(map.set_range_limits_m(5.0, 1.0), ConfigError);
}

TEST(VoxelMap, InvalidSettingsAndBadScansAreErrors) {
  EXPECT_THROW(VoxelMap(0.0, 10), ConfigError);
  EXPECT_THROW(VoxelMap(0.1, 0), ConfigError);
  VoxelMap map(0.1, 10);
  LidarScan s = scan_of({{1, 0, 0}});
  s.valid.clear();
  EXPECT_THROW(map.insert(s, Eigen::Matrix4d::Identity()), InputError);
  EXPECT_THROW(map.write_ply("/nonexistent/dir/map.ply"), InputError);
}

}  // namespace
}  // namespace lvo::test
