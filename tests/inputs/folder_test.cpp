// KITTI / PCD / PLY folders: the file readers, the spherical organizer (pixel of a point with
// known elevation/azimuth, nearest point wins, FOV), times.txt, and a KITTI folder made from a
// real scan running through `lvo run`.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "e2e/cli_runner.hpp"
#include "inputs/input_test_util.hpp"
#include "lvo/errors.hpp"
#include "lvo/ouster/xyz_lut.hpp"
#include "lvo/sources/folder_scan_source.hpp"
#include "lvo/sources/point_files.hpp"
#include "lvo/sources/spherical_organizer.hpp"
#include "support/test_data.hpp"

using namespace lvo;
namespace fs = std::filesystem;

namespace {

struct P {
  float x, y, z, r;
};

void write_kitti(const fs::path& f, const std::vector<P>& pts) {
  std::ofstream out(f, std::ios::binary);
  out.write(reinterpret_cast<const char*>(pts.data()), static_cast<std::streamsize>(pts.size() * sizeof(P)));
}

void write_pcd(const fs::path& f, const std::vector<P>& pts, bool binary) {
  std::ofstream out(f, std::ios::binary);
  out << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH " << pts.size()
      << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << pts.size() << "\nDATA " << (binary ? "binary" : "ascii") << "\n";
  if (binary) out.write(reinterpret_cast<const char*>(pts.data()), static_cast<std::streamsize>(pts.size() * sizeof(P)));
  else
    for (const P& p : pts) out << p.x << " " << p.y << " " << p.z << " " << p.r << "\n";
}

void write_ply(const fs::path& f, const std::vector<P>& pts, bool binary) {
  std::ofstream out(f, std::ios::binary);
  out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\nelement vertex " << pts.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nproperty float intensity\nend_header\n";
  if (binary) out.write(reinterpret_cast<const char*>(pts.data()), static_cast<std::streamsize>(pts.size() * sizeof(P)));
  else
    for (const P& p : pts) out << p.x << " " << p.y << " " << p.z << " " << p.r << "\n";
}

/// A point at range r, elevation/azimuth in degrees (sensor frame, azimuth from +X toward +Y).
P at(double r, double elev_deg, double az_deg, float refl = 0.5f) {
  const double e = elev_deg * M_PI / 180, a = az_deg * M_PI / 180;
  return {static_cast<float>(r * std::cos(e) * std::cos(a)), static_cast<float>(r * std::cos(e) * std::sin(a)),
          static_cast<float>(r * std::sin(e)), refl};
}

}  // namespace

TEST(SphericalOrganizer, PointsLandOnTheirBeamAndAzimuthPixel) {
  BeamModel m = sources::resolve_beam_model({}, "kitti");
  EXPECT_EQ(m.rows, 64);
  EXPECT_DOUBLE_EQ(m.fov_up_deg, 2.0);
  auto sensor = std::make_shared<const SensorInfo>(sources::beam_model_sensor(m, "t"));
  sources::PointSet pts;
  auto add = [&](P p) {
    pts.xyz.insert(pts.xyz.end(), {p.x, p.y, p.z});
    pts.reflectivity.push_back(p.r * 255);
  };
  add(at(10, 2.0, 0.0));     // top row, straight ahead -> column W/2
  add(at(20, -24.8, 90.0));  // bottom row, to the left (+Y) -> azimuth decreasing with column: W/4
  add(at(5, -11.0, 180.0));  // middle row, behind -> column 0
  add(at(4, -11.0, 180.0));  // nearer point of the same pixel wins
  add(at(5, 10.0, 0.0));     // above the FOV
  sources::OrganizeStats st;
  const LidarScan s = sources::organize_points(pts, m, sensor, 5'000'000'000, 0, &st);
  EXPECT_EQ(st.placed, 3u);
  EXPECT_EQ(st.outside_fov, 1u);
  EXPECT_EQ(st.occluded, 1u);
  const int W = s.width;
  auto range_at = [&](int u, int v) { return s.range_m[static_cast<std::size_t>(u) * W + v]; };
  EXPECT_NEAR(range_at(0, W / 2), 10.0, 1e-4);
  EXPECT_NEAR(range_at(63, W / 4), 20.0, 1e-4);
  const int mid = static_cast<int>(std::lround((2.0 + 11.0) / (26.8 / 63)));
  EXPECT_NEAR(range_at(mid, 0), 4.0, 1e-4);
  EXPECT_EQ(s.reflectivity[static_cast<std::size_t>(mid) * W], 128);
  EXPECT_EQ(s.column_timestamp_ns[0], 5'000'000'000);
  EXPECT_EQ(s.column_timestamp_ns[W / 2], 5'050'000'000);
  // The model's sensor reproduces pixel-centre directions through the XYZ table.
  const auto lut = ouster::make_xyz_lut(*sensor);
  const std::size_t k = static_cast<std::size_t>(0) * W + W / 2;
  EXPECT_NEAR(lut.direction[3 * k], std::cos(2.0 * M_PI / 180), 1e-9);
  EXPECT_NEAR(lut.direction[3 * k + 1], 0.0, 1e-9);
  EXPECT_NEAR(lut.direction[3 * k + 2], std::sin(2.0 * M_PI / 180), 1e-9);
}

TEST(SphericalOrganizer, ImpossibleBeamModelsAreConfigErrors) {
  BeamModel m;
  m.rows = 1;
  EXPECT_THROW(sources::resolve_beam_model(m, "pcd"), ConfigError);
  m = {};
  m.fov_up_deg = -5;
  m.fov_down_deg = 5;
  EXPECT_THROW(sources::resolve_beam_model(m, "pcd"), ConfigError);
}

TEST(PointFiles, KittiPcdAndPlyReadTheSamePoints) {
  test::TempDir dir;
  std::vector<P> pts;
  for (int i = 0; i < 500; ++i) pts.push_back(at(3 + i * 0.01, -20 + i * 0.08, i * 0.7, (i % 100) / 100.0f));
  write_kitti(dir.path() / "a.bin", pts);
  write_pcd(dir.path() / "a.pcd", pts, false);
  write_pcd(dir.path() / "b.pcd", pts, true);
  write_ply(dir.path() / "a.ply", pts, false);
  write_ply(dir.path() / "b.ply", pts, true);
  const auto k = sources::read_kitti_bin((dir.path() / "a.bin").string());
  ASSERT_EQ(k.size(), 500u);
  for (const char* f : {"a.pcd", "b.pcd", "a.ply", "b.ply"}) {
    const std::string path = (dir.path() / f).string();
    const auto s = fs::path(f).extension() == ".pcd" ? sources::read_pcd(path) : sources::read_ply(path);
    ASSERT_EQ(s.size(), 500u) << f;
    for (std::size_t i = 0; i < s.xyz.size(); ++i) ASSERT_NEAR(s.xyz[i], k.xyz[i], 1e-4) << f;
    ASSERT_EQ(s.signal.size(), 500u) << f;
  }
}

TEST(PointFiles, MalformedFilesAreInputErrors) {
  test::TempDir dir;
  const auto f = dir.path() / "x";
  test::write_bytes(f, std::vector<uint8_t>(17, 0));
  EXPECT_THROW(sources::read_kitti_bin(f.string()), InputError);  // not a multiple of 16
  std::ofstream(f) << "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1000000\nDATA binary\n";
  EXPECT_THROW(sources::read_pcd(f.string()), InputError);  // announces more points than follow
  std::ofstream(f) << "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\nDATA binary_compressed\n";
  EXPECT_THROW(sources::read_pcd(f.string()), InputError);
  std::ofstream(f) << "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty float x\nend_header\n";
  EXPECT_THROW(sources::read_ply(f.string()), InputError);
  std::ofstream(f) << "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n";
  EXPECT_THROW(sources::read_ply(f.string()), InputError);  // second vertex missing
}

TEST(PointFiles, RealMapPly) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto s = sources::read_ply((data / "osfs" / "OS-1-128_v2.3.0_1024x10_lb_n3_map-000.ply").string());
  EXPECT_GT(s.size(), 10000u);
  for (float v : s.xyz) ASSERT_TRUE(std::isfinite(v));
}

TEST(FolderSource, KittiSequenceWithTimesFromARealScanRunsThePipeline) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto s = test::lb_n3(data);
  SourceOptions o;
  o.metadata_path = s.json.string();
  const auto scans = test::read_all_scans(s.pcap.string(), o);
  test::TempDir dir;
  fs::create_directories(dir.path() / "velodyne");
  std::ofstream times(dir.path() / "times.txt");
  times.precision(15);
  for (std::size_t i = 0; i < scans.size(); ++i) {
    std::vector<P> pts;
    for (std::size_t k = 0; k < scans[i].valid.size(); ++k)
      if (scans[i].valid[k])
        pts.push_back({scans[i].xyz_m[3 * k], scans[i].xyz_m[3 * k + 1], scans[i].xyz_m[3 * k + 2], scans[i].reflectivity[k] / 255.0f});
    char name[32];
    std::snprintf(name, sizeof name, "%06zu.bin", i);
    write_kitti(dir.path() / "velodyne" / name, pts);
    times << scans[i].timestamp_ns() * 1e-9 << "\n";
  }
  times.close();
  EXPECT_EQ(sources::detect_folder_format(dir.path().string()), "kitti");
  SourceOptions fo;
  fo.beam_model.rows = 128;
  fo.beam_model.fov_up_deg = 21.0;
  fo.beam_model.fov_down_deg = -21.0;
  const auto organized = test::read_all_scans(dir.path().string(), fo);
  ASSERT_EQ(organized.size(), 3u);
  EXPECT_NEAR(organized[1].timestamp_ns() * 1e-9, scans[1].timestamp_ns() * 1e-9, 1e-5);
  std::size_t valid = 0;
  for (auto v : organized[0].valid) valid += v;
  EXPECT_GT(valid, 128u * 1024u / 3);  // most points keep a pixel of their own
  const auto r = test::run_lvo({"run", "-c", (test::source_dir() / "configs" / "klt_range.yaml").string(), "-i",
                                dir.path().string(), "-o", (dir.path() / "out").string(), "--beam-rows", "128", "--beam-fov-up",
                                "21", "--beam-fov-down", "-21", "--no-progress"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto traj = test::data_lines((dir.path() / "out" / "trajectory.tum").string());
  ASSERT_EQ(traj.size(), 3u);
  // lvo convert turns the folder into a replayable pcap + JSON of the beam model: same pixels,
  // range to the mm, XYZ now the pixel-centre direction x range.
  const auto pcap = dir.path() / "kitti.pcap";
  const auto c = test::run_lvo({"convert", "-i", dir.path().string(), "--beam-rows", "128", "--beam-fov-up", "21", "--beam-fov-down",
                                "-21", "-o", pcap.string()});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto repacked = test::read_all_scans(pcap.string());
  ASSERT_EQ(repacked.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(repacked[i].valid, organized[i].valid);
    EXPECT_EQ(repacked[i].column_timestamp_ns, organized[i].column_timestamp_ns);
    for (std::size_t k = 0; k < organized[i].range_m.size(); ++k) {
      ASSERT_NEAR(repacked[i].range_m[k], organized[i].range_m[k], 0.0006) << k;
      const float* p = &repacked[i].xyz_m[3 * k];
      ASSERT_NEAR(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]), repacked[i].range_m[k], 1e-3) << k;
    }
  }
  // The walker moves forward ~0.22 m per scan in this capture (the pcap run's first step).
  double t, x, y, z;
  ASSERT_EQ(std::sscanf(traj[1].c_str(), "%lf %lf %lf %lf", &t, &x, &y, &z), 4);
  EXPECT_NEAR(std::hypot(x, y), 0.22, 0.1);
}
