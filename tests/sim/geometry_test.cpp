// Geometry of the simulated sensor against first principles: a sensor in a room of known planes
// reads back (through the real reader: pcap -> destagger -> XYZ LUT) the analytic distance along
// each beam, computed here independently from the metadata's beam angles and beam-origin offset
// (FORMATS.md 3.4/3.5). Also: per-column poses (motion distortion), sky, grazing and dark-surface
// dropouts, range quantisation.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "lvo/sim/recording.hpp"
#include "lvo/sim/sensor_metadata.hpp"
#include "sim_test_helpers.hpp"
#include "support/test_data.hpp"

namespace {

using namespace lvo;
using namespace lvo::sim;
using Eigen::Vector3d;

/// Beam of destaggered pixel (u, v) in os_sensor: origin (m) and unit direction, written out
/// from FORMATS.md 3.4 (not through the reader's LUT).
struct Beam {
  Vector3d origin, dir;
  double offset_m;  ///< the beam-origin offset the sensor adds to the distance
};
Beam beam_of(const SensorInfo& s, int u, int v) {
  const int W = s.columns_per_frame;
  const int m = ((v - s.pixel_shift_by_row[u]) % W + W) % W;
  const double pi2 = 2 * std::numbers::pi;
  const double enc = pi2 * (1.0 - static_cast<double>(m) / W);
  const double az = -pi2 * s.beam_azimuth_angles_deg[u] / 360.0, alt = pi2 * s.beam_altitude_angles_deg[u] / 360.0;
  const Vector3d d(std::cos(enc + az) * std::cos(alt), std::sin(enc + az) * std::cos(alt), std::sin(alt));
  const double bx = s.beam_to_lidar_transform[3], bz = s.beam_to_lidar_transform[11];
  const Vector3d o(bx * std::cos(enc), bx * std::sin(enc), bz);
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = s.lidar_to_sensor_transform[4 * r + c];
  return {(T.topLeftCorner<3, 3>() * o + T.topRightCorner<3, 1>()) * 1e-3, T.topLeftCorner<3, 3>() * d,
          std::hypot(bx, bz) * 1e-3};
}

/// Distance from inside an axis-aligned room to its walls along a ray.
double room_distance(const lvo::sim::test::RoomPlanes& p, const Vector3d& o, const Vector3d& d) {
  const double lo[3] = {p.x_min, p.y_min, p.floor_z}, hi[3] = {p.x_max, p.y_max, p.ceiling_z};
  double t = 1e300;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) continue;
    t = std::min(t, ((d[k] > 0 ? hi[k] : lo[k]) - o[k]) / d[k]);
  }
  return t;
}

/// Simulates `scans` scans and reads them back through the pcap reader.
std::vector<LidarScan> simulate_and_read(const Scene& scene, const Trajectory& traj, const SensorModelOptions& options,
                                         UdpProfile profile, uint64_t scans = 1) {
  lvo::test::TempDir dir("lvo_sim_geometry");
  const SensorModel model(lvo::sim::test::nominal_sensor(profile), scene, traj, options, 5);
  const SimSummary s = write_simulated_recording(model, scans, dir.path().string(), "geometry test");
  return lvo::sim::test::read_scans(s.files.pcap, s.files.json);
}

struct Residuals {
  std::vector<double> range_m;  ///< measured - analytic, valid pixels
  double worst_xyz_m = 0;       ///< reader XYZ vs analytic hit point
  std::size_t pixels = 0, valid = 0;
};

/// Compares a scan of the room with the analytic ranges, the sensor at T_world_sensor(t) with t
/// the firing time of each pixel's column.
Residuals compare_with_room(const LidarScan& scan, const lvo::sim::test::RoomPlanes& room, const Trajectory& traj,
                            uint64_t t0_ns) {
  Residuals r;
  const SensorInfo& s = *scan.sensor;
  for (int u = 0; u < scan.height; ++u)
    for (int v = 0; v < scan.width; ++v) {
      const std::size_t k = static_cast<std::size_t>(u) * scan.width + v;
      ++r.pixels;
      if (!scan.valid[k]) continue;
      ++r.valid;
      const Beam b = beam_of(s, u, v);
      const double t_s = static_cast<double>(scan.pixel_timestamp_ns(u, v) - static_cast<int64_t>(t0_ns)) * 1e-9;
      const Eigen::Isometry3d T = traj.T_world_sensor(t_s);
      const double dist = room_distance(room, T * b.origin, T.linear() * b.dir);
      r.range_m.push_back(scan.range_m[k] - (dist + b.offset_m));
      // The reader's XYZ against the analytic hit point, in os_sensor at the pixel's own pose.
      const Vector3d hit = b.origin + dist * b.dir;
      const Vector3d xyz(scan.xyz_m[3 * k], scan.xyz_m[3 * k + 1], scan.xyz_m[3 * k + 2]);
      r.worst_xyz_m = std::max(r.worst_xyz_m, (xyz - hit).norm());
    }
  return r;
}

double rms(const std::vector<double>& v) {
  double s = 0;
  for (const double x : v) s += x * x;
  return v.empty() ? 0 : std::sqrt(s / v.size());
}
double mean(const std::vector<double>& v) {
  double s = 0;
  for (const double x : v) s += x;
  return v.empty() ? 0 : s / v.size();
}
double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (const double x : v) m = std::max(m, std::abs(x));
  return m;
}

const lvo::sim::test::RoomPlanes kRoom;
const Eigen::Isometry3d kInside = lvo::sim::test::pose(0.3, -0.7, 0.1, 0.4);

TEST(SimGeometry, NoiseFreeRangesAreTheAnalyticDistanceToTheMillimetre) {
  const auto scene = lvo::sim::test::room_scene(kRoom, 0.5);
  SensorModelOptions o;
  o.noise = false;
  const Trajectory traj = static_trajectory(kInside);
  const auto scans = simulate_and_read(*scene, traj, o, UdpProfile::Rng19Rfl8Sig16Nir16);
  ASSERT_EQ(scans.size(), 1u);
  const Residuals r = compare_with_room(scans[0], kRoom, traj, o.start_timestamp_ns);
  EXPECT_EQ(r.valid, r.pixels) << "a closed bright room returns everywhere";
  EXPECT_LE(max_abs(r.range_m), 0.0006);  // millimetre quantisation (+ float)
  EXPECT_LE(r.worst_xyz_m, 0.0007) << "the reader's XYZ is the ray-cast hit point";
}

TEST(SimGeometry, NoisyRangesScatterAroundTheAnalyticDistanceWithinTheNoise) {
  const auto scene = lvo::sim::test::room_scene(kRoom, 0.5);
  const Trajectory traj = static_trajectory(kInside);
  const auto scans = simulate_and_read(*scene, traj, SensorModelOptions{}, UdpProfile::Rng19Rfl8Sig16Nir16);
  ASSERT_EQ(scans.size(), 1u);
  const Residuals r = compare_with_room(scans[0], kRoom, traj, SensorModelOptions{}.start_timestamp_ns);
  EXPECT_GT(static_cast<double>(r.valid) / r.pixels, 0.995);
  EXPECT_LT(std::abs(mean(r.range_m)), 0.002) << "unbiased";
  EXPECT_GT(rms(r.range_m), 0.007) << "there is noise";
  EXPECT_LT(rms(r.range_m), 0.03) << "of 1-3 cm";
  const auto outside = std::count_if(r.range_m.begin(), r.range_m.end(), [](double e) { return std::abs(e) > 0.1; });
  EXPECT_LT(static_cast<double>(outside) / r.range_m.size(), 0.002);
}

TEST(SimGeometry, Rng15RangesAreQuantisedTo8mm) {
  const auto scene = lvo::sim::test::room_scene(kRoom, 0.5);
  SensorModelOptions o;
  o.noise = false;
  const Trajectory traj = static_trajectory(kInside);
  const auto scans = simulate_and_read(*scene, traj, o, UdpProfile::Rng15Rfl8Nir8);
  const Residuals r = compare_with_room(scans.at(0), kRoom, traj, o.start_timestamp_ns);
  EXPECT_EQ(r.valid, r.pixels);
  EXPECT_LE(max_abs(r.range_m), 0.0046) << "millimetres, then 8 mm units";
  for (const float range : scans[0].range_m) ASSERT_EQ(std::lround(range * 1000.0f) % 8, 0);
}

TEST(SimGeometry, EachColumnIsMeasuredFromItsOwnPose) {
  // 3 m/s along x with a yaw rate: over a sweep the sensor moves 0.3 m and turns 3 deg.
  const auto scene = lvo::sim::test::room_scene(kRoom, 0.5);
  SensorModelOptions o;
  o.noise = false;
  const Trajectory moving = constant_velocity_trajectory(kInside, {3.0, 0.5, 0.0}, 0.5);
  const auto scans = simulate_and_read(*scene, moving, o, UdpProfile::Rng19Rfl8Sig16Nir16, 2);
  ASSERT_EQ(scans.size(), 2u);
  for (const LidarScan& scan : scans) {
    const Residuals per_column = compare_with_room(scan, kRoom, moving, o.start_timestamp_ns);
    EXPECT_LE(max_abs(per_column.range_m), 0.0006);
  }
  // With one pose per scan (no motion during the sweep) the same scan would not fit.
  const double t_scan = (scans[1].timestamp_ns() - static_cast<int64_t>(o.start_timestamp_ns)) * 1e-9;
  const Trajectory frozen = static_trajectory(moving.T_world_sensor(t_scan));
  const Residuals one_pose = compare_with_room(scans[1], kRoom, frozen, o.start_timestamp_ns);
  EXPECT_GT(max_abs(one_pose.range_m), 0.1);
}

TEST(SimGeometry, NoReturnFromTheSkyOrFromFarGrazingGround) {
  // A flat ground 1.5 m below, nothing else: the upper half sees sky, the lower half the ground
  // at shallower and shallower angles towards the horizon.
  auto scene = std::make_unique<Scene>();
  const uint16_t m = scene->add_material(material::uniform(0.5));
  scene->add(make_box_between({-1000, -1000, -2}, {1000, 1000, -1.5}, m));
  scene->build_acceleration(50.0);
  SensorModelOptions o;
  o.noise = false;
  const Trajectory traj = static_trajectory(Eigen::Isometry3d::Identity());
  const auto scans = simulate_and_read(*scene, traj, o, UdpProfile::Rng19Rfl8Sig16Nir16);
  const LidarScan& scan = scans.at(0);
  std::size_t sky = 0, sky_returns = 0, near = 0, near_returns = 0, far = 0, far_returns = 0;
  for (int u = 0; u < scan.height; ++u)
    for (int v = 0; v < scan.width; ++v) {
      const Beam b = beam_of(*scan.sensor, u, v);
      const bool ret = scan.valid[static_cast<std::size_t>(u) * scan.width + v];
      if (b.dir.z() >= 0) {
        ++sky;
        sky_returns += ret;
        continue;
      }
      const double dist = (-1.5 - b.origin.z()) / b.dir.z();
      if (dist < 10) {
        ++near;
        near_returns += ret;
      } else if (dist > 40) {
        ++far;
        far_returns += ret;
      }
    }
  ASSERT_GT(sky, 1000u);
  ASSERT_GT(far, 1000u);
  EXPECT_EQ(sky_returns, 0u);
  EXPECT_EQ(near_returns, near);
  EXPECT_EQ(far_returns, 0u) << "beyond 40 m a 50 % surface at grazing incidence is below the detection threshold";
}

/// Sensor at the origin facing a single wall 6 m away along +x of the world.
double wall_return_fraction(double albedo, double* reflectivity_mean = nullptr) {
  auto scene = std::make_unique<Scene>();
  const uint16_t m = scene->add_material(material::uniform(albedo));
  scene->add(make_box_between({6, -50, -50}, {7, 50, 50}, m));
  scene->build_acceleration(2.0);
  SensorModelOptions o;
  o.noise = false;
  const Trajectory traj = static_trajectory(Eigen::Isometry3d::Identity());
  const auto scans = simulate_and_read(*scene, traj, o, UdpProfile::Rng19Rfl8Sig16Nir16);
  const LidarScan& scan = scans.at(0);
  std::size_t facing = 0, returns = 0;
  double refl = 0;
  for (int u = 0; u < scan.height; ++u)
    for (int v = 0; v < scan.width; ++v) {
      const Beam b = beam_of(*scan.sensor, u, v);
      if (b.dir.x() < 0.97) continue;  // near-normal incidence on the wall
      ++facing;
      const std::size_t k = static_cast<std::size_t>(u) * scan.width + v;
      if (scan.valid[k]) {
        ++returns;
        refl += scan.reflectivity[k];
      }
    }
  if (reflectivity_mean) *reflectivity_mean = returns ? refl / returns : 0;
  return facing ? static_cast<double>(returns) / facing : -1;
}

TEST(SimGeometry, VeryDarkSurfacesGiveNoReturnAndReflectivityIsCalibrated) {
  double refl = 0;
  EXPECT_EQ(wall_return_fraction(0.5, &refl), 1.0);
  EXPECT_NEAR(refl, 50.0 * 0.985, 2.0) << "reflectivity = 100 x albedo x cos(incidence) for a Lambertian wall";
  EXPECT_EQ(wall_return_fraction(0.001), 0.0);
}

}  // namespace
