// The hallway scene (`lvo sim --scene hallway`): a corridor that is featureless in geometry.
// Its cross-section is the same at every x (walls at y = +-1.2 m, floor z = 0, ceiling z = 2.7 m),
// nothing within the sensor's reach has a surface normal with an x component (so geometry cannot
// observe motion along x), the end walls are beyond the 150 m maximum range from every point of
// the routes, and the walls and ceiling are textured along x (what the image features see). A
// noise-free scan read back through the real reader lies on the four planes.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "lvo/sim/radiometry.hpp"
#include "lvo/sim/recording.hpp"
#include "lvo/sim/rounded_path.hpp"
#include "lvo/sim/scene_builders.hpp"
#include "lvo/sim/trajectory.hpp"
#include "sim_test_helpers.hpp"
#include "support/test_data.hpp"

namespace {

using namespace lvo;
using namespace lvo::sim;
using Eigen::Vector3d;

constexpr double kHalfWidth = 1.2, kCeiling = 2.7, kEndWall = 200.0;

/// Distance along a ray from inside the hallway's box to its walls, floor, ceiling or end walls.
double hallway_distance(const Vector3d& o, const Vector3d& d) {
  const double lo[3] = {-kEndWall, -kHalfWidth, 0.0}, hi[3] = {kEndWall, kHalfWidth, kCeiling};
  double t = 1e300;
  for (int k = 0; k < 3; ++k)
    if (std::abs(d[k]) > 1e-12) t = std::min(t, ((d[k] > 0 ? hi[k] : lo[k]) - o[k]) / d[k]);
  return t;
}

struct Cast {
  bool hit = false;
  SurfaceHit surface;
};
Cast cast(const Scene& scene, const Vector3d& o, const Vector3d& d, RayScratch& scratch) {
  Cast c;
  c.hit = scene.intersect(Ray{o, d.normalized()}, 1e-4, 1000.0, c.surface, scratch);
  return c;
}

TEST(Hallway, CrossSectionIsTheSameAtEveryX) {
  const auto scene = build_scene(SceneKind::Hallway, 1);
  RayScratch scratch = scene->make_scratch();
  // Directions in the y-z plane (the cross-section) and slanted ones, from several points along
  // the corridor (inside and outside the walked stretch |x| <= 40 m).
  for (const double x : {-150.0, -40.0, -12.3, 0.0, 7.7, 25.0, 40.0, 150.0})
    for (int k = 0; k < 72; ++k) {
      const double a = 2 * std::numbers::pi * k / 72;
      for (const double slant : {0.0, 0.4, -0.9}) {
        const Vector3d o(x, 0.3, 1.5), d = Vector3d(slant, std::cos(a), std::sin(a)).normalized();
        const Cast c = cast(*scene, o, d, scratch);
        ASSERT_TRUE(c.hit) << "closed corridor, x = " << x << ", direction " << d.transpose();
        ASSERT_NEAR(c.surface.t, hallway_distance(o, d), 1e-9) << "x = " << x << ", direction " << d.transpose();
        ASSERT_LT(std::abs(c.surface.normal.x()), 1e-12) << "a flat wall, floor or ceiling, x = " << x;
      }
    }
}

TEST(Hallway, NoSurfaceFacingAlongTheAxisWithinRangeOfTheRoutes) {
  // From the walk's start and turning points and in between, rays in every direction: every
  // surface within the sensor's maximum range has a normal without x component; only the end
  // walls (which face x) are hit, and they are beyond the maximum range.
  const auto scene = build_scene(SceneKind::Hallway, 1);
  RayScratch scratch = scene->make_scratch();
  const double max_range = RadiometryParams{}.max_range_m;
  std::size_t end_wall_hits = 0;
  for (const double x : {-40.0, -30.0, 0.0, 17.0, 40.0})
    for (int i = 0; i < 64; ++i)
      for (int j = -15; j <= 15; ++j) {
        const double az = 2 * std::numbers::pi * i / 64, el = j * 0.05;  // +-43 deg: the OS-0's field of view
        const Vector3d d(std::cos(az) * std::cos(el), std::sin(az) * std::cos(el), std::sin(el));
        const Cast c = cast(*scene, Vector3d(x, 0.0, 1.5), d, scratch);
        ASSERT_TRUE(c.hit);
        if (std::abs(c.surface.normal.x()) > 1e-12) {
          ++end_wall_hits;
          EXPECT_GT(c.surface.t, max_range + 5.0) << "x = " << x << ": an end wall within range";
        }
      }
  EXPECT_GT(end_wall_hits, 0u) << "the rays straight along the axis do reach the end walls";
}

TEST(Hallway, WallsAndCeilingAreTexturedAlongTheAxis) {
  const auto scene = build_scene(SceneKind::Hallway, 1);
  RayScratch scratch = scene->make_scratch();
  for (const Vector3d& dir : {Vector3d(0, -1, 0), Vector3d(0, 1, 0), Vector3d(0, 0, 1)}) {
    double sum = 0, sum2 = 0, emission = 0;
    int n = 0;
    for (double x = -20.0; x < 20.0; x += 0.05) {
      const Ray ray{Vector3d(x, 0.0, 1.4), dir};
      SurfaceHit hit;
      ASSERT_TRUE(scene->intersect(ray, 1e-4, 10.0, hit, scratch));
      const SurfaceSample s = scene->shade(ray, hit, 0.01);
      sum += s.albedo;
      sum2 += s.albedo * s.albedo;
      emission = std::max(emission, s.emission);
      ++n;
    }
    const double mean = sum / n, std = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
    std::printf("albedo along x, direction (%g %g %g): mean %.3f, std %.3f\n", dir.x(), dir.y(), dir.z(), mean, std);
    EXPECT_GT(std, 0.05) << "albedo along x varies (doors, posters, paint, lamps), direction " << dir.transpose();
    if (dir.z() > 0) {
      EXPECT_GT(emission, 100.0) << "the flush lamps glow in the near-IR";
    }
  }
  EXPECT_GE(scene->illumination.lamps.size(), 100u);
  EXPECT_EQ(scene->illumination.sun_photons, 0.0) << "no windows";
}

TEST(Hallway, RoutesRunDownTheMiddleFarFromTheEndWalls) {
  const auto scene = build_scene(SceneKind::Hallway, 1);
  for (const auto* route : {&scene->paths.walk, &scene->paths.loop}) {
    const RoundedPath path(*route, true, scene->paths.corner_radius_m);
    for (double s = 0; s < path.length_m(); s += 0.1) {
      const Eigen::Vector2d p = path.position(s);
      ASSERT_LT(std::abs(p.y()), 0.3) << "s = " << s;
      ASSERT_LT(std::abs(p.x()) + RadiometryParams{}.max_range_m, kEndWall - 5.0) << "s = " << s;
    }
  }
  // The walk starts along +x: a minute of walking (~75 m) is straight down the corridor.
  const Trajectory walk = make_trajectory(TrajectoryKind::Walk, *scene, 60.0, 1);
  const Eigen::Isometry3d T0 = walk.T_world_sensor(0.0), T1 = walk.T_world_sensor(50.0);
  EXPECT_GT(T1.translation().x() - T0.translation().x(), 55.0);
  EXPECT_LT(std::abs(T1.translation().y()), 0.5);
  const Trajectory loop = make_trajectory(TrajectoryKind::Loop, *scene, 90.0, 1);
  EXPECT_LT((loop.T_world_sensor(0.0).translation() - loop.T_world_sensor(90.0).translation()).norm(), 1e-6);
}

TEST(Hallway, NoiseFreeScanLiesOnTheFourPlanesAndEndsShortOfTheEndWalls) {
  const auto scene = build_scene(SceneKind::Hallway, 1);
  const Eigen::Isometry3d T = lvo::sim::test::pose(3.0, 0.1, 1.5, 0.2);  // 11 deg off the axis
  const Trajectory traj = static_trajectory(T);
  SensorModelOptions o;
  o.noise = false;
  lvo::test::TempDir dir("lvo_sim_hallway");
  const SensorModel model(lvo::sim::test::nominal_sensor(), *scene, traj, o, 5);
  const SimSummary sum = write_simulated_recording(model, 1, dir.path().string(), "hallway test");
  const auto scans = lvo::sim::test::read_scans(sum.files.pcap, sum.files.json);
  ASSERT_EQ(scans.size(), 1u);
  const LidarScan& scan = scans[0];
  std::size_t valid = 0, on_walls = 0, beyond_25m = 0;
  double farthest = 0;
  for (std::size_t k = 0; k < scan.valid.size(); ++k) {
    if (!scan.valid[k]) continue;
    ++valid;
    const Vector3d p = T * Vector3d(scan.xyz_m[3 * k], scan.xyz_m[3 * k + 1], scan.xyz_m[3 * k + 2]);
    const double to_plane = std::min({std::abs(p.y() - kHalfWidth), std::abs(p.y() + kHalfWidth), std::abs(p.z()),
                                      std::abs(p.z() - kCeiling)});
    // Millimetre ranges (and float XYZ) of a point up to ~30 m away.
    ASSERT_LT(to_plane, 0.003) << "point " << p.transpose() << " is on no wall, floor or ceiling";
    on_walls += std::abs(std::abs(p.y()) - kHalfWidth) < 0.003;
    const double along = std::abs(p.x() - T.translation().x());
    beyond_25m += along > 25.0;
    farthest = std::max(farthest, along);
  }
  std::printf("hallway scan: %zu of %zu pixels return, %zu on the side walls, farthest %.1f m along x, %zu beyond 25 m\n",
              valid, scan.valid.size(), on_walls, farthest, beyond_25m);
  EXPECT_GT(valid, scan.valid.size() / 2) << "a closed corridor returns from most directions";
  EXPECT_GT(on_walls, valid / 4);
  // At grazing incidence the walls stop returning a few tens of metres out (no return from the
  // end walls 197 m ahead, nor from the far walls), so nothing in the scan faces along x.
  EXPECT_LT(farthest, 30.0);  // measured 22.6 m
  EXPECT_LT(beyond_25m, valid / 100);
}

}  // namespace
