// XYZ look-up table checked two ways: against the closed-form formula of FORMATS.md 3.4, and
// end to end: the lb_n3 frames, moved by the SDK's reference poses, must land on the SDK's map.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <unordered_map>

#include "lvo/ouster/metadata_json.hpp"
#include "lvo/ouster/xyz_lut.hpp"
#include "lvo/scan_source.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<Eigen::Vector3f> read_ply_xyz(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line, header;
  std::size_t vertices = 0;
  while (std::getline(in, line) && line != "end_header") {
    header += line + "\n";
    if (line.rfind("element vertex ", 0) == 0) vertices = std::stoul(line.substr(15));
  }
  EXPECT_NE(header.find("format binary_little_endian 1.0"), std::string::npos);
  EXPECT_NE(header.find("property float x\nproperty float y\nproperty float z\n"), std::string::npos);
  std::vector<float> raw(vertices * 3);
  in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(raw.size() * sizeof(float)));
  EXPECT_EQ(static_cast<std::size_t>(in.gcount()), raw.size() * sizeof(float));
  std::vector<Eigen::Vector3f> pts(vertices);
  for (std::size_t i = 0; i < vertices; ++i) pts[i] = {raw[3 * i], raw[3 * i + 1], raw[3 * i + 2]};
  return pts;
}

std::vector<Eigen::Isometry3d> read_kitti_poses(const fs::path& path) {
  std::ifstream in(path);
  std::vector<Eigen::Isometry3d> poses;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) ss >> m(r, c);
    if (ss) poses.emplace_back(m);
  }
  return poses;
}

/// Nearest-neighbour distance via a hash of cubic cells; searches the 27 cells around the query,
/// so distances beyond one cell are reported as `cell_m` (enough for a median of a few cm).
class VoxelGrid {
 public:
  VoxelGrid(const std::vector<Eigen::Vector3f>& pts, float cell_m) : pts_(pts), cell_(cell_m) {
    for (std::size_t i = 0; i < pts.size(); ++i) cells_[key(cell_of(pts[i]))].push_back(static_cast<uint32_t>(i));
  }
  float nearest(const Eigen::Vector3f& q) const {
    const Eigen::Vector3i c = cell_of(q);
    float best = cell_ * cell_;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = cells_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells_.end()) continue;
          for (uint32_t i : it->second) best = std::min(best, (pts_[i] - q).squaredNorm());
        }
    return std::sqrt(best);
  }

 private:
  Eigen::Vector3i cell_of(const Eigen::Vector3f& p) const { return (p / cell_).array().floor().cast<int>(); }
  static int64_t key(const Eigen::Vector3i& c) {
    return (int64_t{c.x()} & 0x1FFFFF) | ((int64_t{c.y()} & 0x1FFFFF) << 21) | ((int64_t{c.z()} & 0x1FFFFF) << 42);
  }
  const std::vector<Eigen::Vector3f>& pts_;
  float cell_;
  std::unordered_map<int64_t, std::vector<uint32_t>> cells_;
};

double median(std::vector<float> v) {
  if (v.empty()) return 1e9;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

TEST(OusterXyz, LutMatchesTheClosedFormFormula) {
  LVO_REQUIRE_OUSTER_DATA(data);
  // FW 2.5 metadata: has a real beam_to_lidar_transform and the default lidar_to_sensor.
  const auto s = lvo::ouster::parse_metadata_file((data / "metadata" / "2_5_0_os-992146000760-128.json").string());
  const auto lut = lvo::ouster::make_xyz_lut(s);
  const int W = s.columns_per_frame;
  const double bx = s.beam_to_lidar_transform[3], bz = s.beam_to_lidar_transform[11];
  const double n = std::hypot(bx, bz);
  const auto& T = s.lidar_to_sensor_transform;
  const uint32_t r_mm = 12345;
  for (int i : {0, 17, 64, 127}) {
    for (int m : {0, 1, 255, 512, 1023}) {
      const double te = 2 * std::numbers::pi * (1.0 - static_cast<double>(m) / W);
      const double ta = -2 * std::numbers::pi * s.beam_azimuth_angles_deg[i] / 360.0;
      const double phi = 2 * std::numbers::pi * s.beam_altitude_angles_deg[i] / 360.0;
      const double xl = (r_mm - n) * std::cos(te + ta) * std::cos(phi) + bx * std::cos(te);
      const double yl = (r_mm - n) * std::sin(te + ta) * std::cos(phi) + bx * std::sin(te);
      const double zl = (r_mm - n) * std::sin(phi) + bz;
      float out[3];
      const uint32_t single[1] = {r_mm};
      lvo::ouster::XyzLut one = lut;  // evaluate just pixel (i, m)
      const std::size_t k = static_cast<std::size_t>(i) * W + m;
      one.direction.assign(lut.direction.begin() + 3 * k, lut.direction.begin() + 3 * k + 3);
      one.offset_m.assign(lut.offset_m.begin() + 3 * k, lut.offset_m.begin() + 3 * k + 3);
      lvo::ouster::cartesian(one, single, out);
      for (int r = 0; r < 3; ++r) {
        const double expected_mm = T[4 * r] * xl + T[4 * r + 1] * yl + T[4 * r + 2] * zl + T[4 * r + 3];
        EXPECT_NEAR(out[r], expected_mm * 0.001, 1e-5) << "row " << i << " col " << m << " axis " << r;
      }
    }
  }
  // Column 0 (encoder angle 0 = 2*pi) of a beam with ~0 azimuth points along lidar +X, which the
  // default lidar_to_sensor turns into sensor -X (the connector side is the back).
  EXPECT_LT(lut.direction[3 * (64 * W)], -0.99);
}

TEST(OusterXyz, FramesMovedByReferencePosesOverlapTheReferenceMap) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto map = read_ply_xyz(data / "osfs" / "OS-1-128_v2.3.0_1024x10_lb_n3_map-000.ply");
  ASSERT_EQ(map.size(), 155000u);
  const auto poses = read_kitti_poses(data / "pcaps" / "OS-1-128_v2.3.0_1024x10_lb_n3_poses_kitti.txt");
  ASSERT_EQ(poses.size(), 3u);
  const VoxelGrid grid(map, 0.5f);

  lvo::SourceOptions opt;
  opt.metadata_path = (data / "pcaps" / "OS-1-128_v2.3.0_1024x10.json").string();
  auto src = lvo::open_scan_source((data / "pcaps" / "OS-1-128_v2.3.0_1024x10_lb_n3.pcap").string(), opt);
  std::size_t frame = 0;
  while (auto scan = src->next()) {
    ASSERT_LT(frame, poses.size());
    const Eigen::Isometry3f pose = poses[frame].cast<float>();
    const Eigen::Isometry3f inverse = pose.inverse();
    std::vector<float> as_is, inverted;
    const std::size_t n = static_cast<std::size_t>(scan->height) * scan->width;
    for (std::size_t k = 0; k < n; k += 7) {
      if (!scan->valid[k]) continue;
      const Eigen::Vector3f p(scan->xyz_m[3 * k], scan->xyz_m[3 * k + 1], scan->xyz_m[3 * k + 2]);
      as_is.push_back(grid.nearest(pose * p));
      inverted.push_back(grid.nearest(inverse * p));
    }
    const double med = median(as_is), med_inv = median(inverted);
    const auto within_1mm = std::count_if(as_is.begin(), as_is.end(), [](float d) { return d < 1e-3f; });
    const double exact = static_cast<double>(within_1mm) / static_cast<double>(as_is.size());
    std::printf("frame %zu: %zu points, NN median %.4f m (poses as given), %.4f m (inverted), %.1f%% within 1 mm\n",
                frame, as_is.size(), med, med_inv, 100.0 * exact);
    EXPECT_LT(med, 0.05) << "frame " << frame;
    if (frame == 0) {
      // The map holds frame 0 unchanged (identity pose, no motion yet): a large share of our
      // points coincide with map points to < 1 mm, i.e. our os_sensor XYZ equals the SDK's. An
      // os_lidar cloud (180 deg about z, 36 mm lower) would match nothing.
      EXPECT_GT(exact, 0.3);
    } else {
      // The poses map os_sensor into the map frame as given; inverting them is clearly worse
      // once the sensor has moved (~0.25 m per frame along x). Frames 1 and 2 were dewarped by
      // the SDK's per-column SLAM poses, which a per-frame pose cannot reproduce: ~4 cm median.
      EXPECT_GT(med_inv, med + 0.02) << "frame " << frame;
    }
    ++frame;
  }
  EXPECT_EQ(frame, 3u);
}
