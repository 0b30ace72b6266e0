// The open field: gently rolling grassland with a dirt track and a spoil heap, an excavator at
// work, a container, a shed, a fence line, power poles and a few trees, mostly far away. Most
// beams see sky or grazing ground: the case where image-feature odometry degrades.
#include <cmath>

#include <Eigen/Geometry>

#include "lvo/sim/random.hpp"
#include "lvo/sim/rounded_path.hpp"
#include "lvo/sim/scene_builders.hpp"
#include "lvo/sim/scene_objects.hpp"
#include "lvo/sim/textures.hpp"

namespace lvo::sim {

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kHalf = 160.0;
const Vector2d kHeap(26.0, 13.0);
const Vector2d kExcavator(21.0, -5.0);

struct Terrain {
  double p1, p2, p3;
  uint64_t seed;
  double operator()(double x, double y) const {
    double z = 1.1 * std::sin(x / 37.0 + p1) * std::cos(y / 41.0 + p2) + 0.5 * std::sin((x + y) / 23.0 + p3) +
               0.35 * (texture::value_noise(seed, x / 9.0, y / 9.0) - 0.5);
    const double d2 = (Vector2d(x, y) - kHeap).squaredNorm();
    z += 2.4 * std::exp(-d2 / (2 * 4.0 * 4.0));  // spoil heap
    return z - base;
  }
  double base = 0;  // so that the origin is at height 0
};

std::vector<Vector2d> walk_route() { return {{-10, -2}, {8, -15}, {36, -16}, {42, 8}, {12, 24}, {-16, 14}}; }

std::vector<Vector2d> loop_route() {
  std::vector<Vector2d> circle;  // 17 m around the excavator
  for (int k = 0; k < 16; ++k) {
    const double a = -M_PI / 2 + k * M_PI / 8;
    circle.push_back(kExcavator + 17.0 * Vector2d(std::cos(a), std::sin(a)));
  }
  return circle;
}

/// Nothing stands on the routes the trajectories follow.
bool off_routes(const Vector2d& p, double margin) {
  return distance_to_polyline(walk_route(), p) > margin && distance_to_polyline(loop_route(), p) > margin;
}

bool on_track(double x, double y) { return std::abs(y - 7.0 * std::sin(x / 28.0) + 2.0) < 2.2; }

/// Excavator: tracks, turntable body, cab, boom, arm and bucket, in yellow paint.
void add_excavator(Scene& scene, const Palette& pal, const Terrain& terrain, double yaw, uint16_t paint) {
  const Vector3d g(kExcavator.x(), kExcavator.y(), terrain(kExcavator.x(), kExcavator.y()));
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  const auto at = [&](double x, double y, double z) -> Vector3d { return g + Rz * Vector3d(x, y, z); };
  for (const double side : {-1.0, 1.0}) scene.add(make_box(at(0, side * 1.15, 0.45), {2.3, 0.35, 0.45}, Rz, pal.rubber));
  scene.add(make_box(at(-0.3, 0, 1.45), {1.6, 1.3, 0.55}, Rz, paint));  // upper structure
  scene.add(make_box(at(-1.7, 0, 1.35), {0.35, 1.25, 0.45}, Rz, pal.metal_dark));  // counterweight
  scene.add(make_box(at(0.6, 0.75, 2.55), {0.55, 0.5, 0.65}, Rz, pal.car_cabin));  // cab
  // Boom up at 40 deg, arm down at 65 deg, bucket at the end.
  const auto link = [&](const Vector3d& from, double length, double pitch_deg, double half_w, double half_h) {
    const Eigen::Matrix3d R = Rz * Eigen::AngleAxisd(-pitch_deg * M_PI / 180.0, Vector3d::UnitY()).toRotationMatrix();
    const Vector3d dir = R * Vector3d::UnitX();
    scene.add(make_box(from + 0.5 * length * dir, {0.5 * length, half_w, half_h}, R, paint));
    return Vector3d(from + length * dir);
  };
  const Vector3d boom_end = link(at(0.9, -0.3, 1.9), 5.2, 40.0, 0.22, 0.3);
  const Vector3d arm_end = link(boom_end, 2.9, -65.0, 0.17, 0.22);
  scene.add(make_box(arm_end + Vector3d(0, 0, -0.3), {0.5, 0.55, 0.4}, Rz, pal.metal_dark));
}

void add_far_objects(Scene& scene, const Palette& pal, const Terrain& terrain, uint64_t seed) {
  KeyedRng rng(hash_keys({seed, 0xF1E1D}));
  const auto ground = [&](double x, double y) { return Vector3d(x, y, terrain(x, y)); };
  // Shipping container and a site shed.
  const uint16_t steel = scene.add_material([seed](const SurfacePoint& s) {
    return SurfaceSample{0.32 - 0.1 * texture::line_coverage(s.uv.x(), 0.3, 0.1, s.footprint_m)};  // corrugation
  });
  const Vector3d c = ground(-52, 38);
  scene.add(make_box_yaw(c + Vector3d(0, 0, 1.2), {3.05, 1.22, 1.3}, 0.4, steel));
  const Vector3d shed = ground(64, -47);
  scene.add(make_box_yaw(shed + Vector3d(0, 0, 1.3), {2.5, 1.5, 1.5}, -0.2, pal.metal_light));
  add_car(scene, pal, ground(14, 5), 0.3, seed + 1);
  // Fence line 35 m south: posts every 3 m (thin: often between two columns).
  for (double x = -60; x <= 60; x += 3.0) {
    const Vector3d p = ground(x, -35);
    scene.add(make_cylinder(p.head<2>(), 0.05, p.z() - 0.2, p.z() + 1.25, pal.wood));
  }
  // Power line 60 m north: poles with cross arms.
  for (double x = -120; x <= 120; x += 40) {
    const Vector3d p = ground(x, 60);
    scene.add(make_cylinder(p.head<2>(), 0.15, p.z() - 0.5, p.z() + 9.0, pal.wood));
    scene.add(make_box_between(p + Vector3d(-0.08, -1.0, 8.4), p + Vector3d(0.08, 1.0, 8.55), pal.wood));
  }
  // Trees in two loose clusters and a few alone, 40-120 m out.
  for (int k = 0; k < 12; ++k) {
    const double a = rng.uniform(0.0, 2 * M_PI), r = rng.uniform(40.0, 120.0);
    const Vector2d p = k < 5 ? Vector2d(-70 + rng.uniform(-12, 12), -60 + rng.uniform(-12, 12))
                             : Vector2d(r * std::cos(a), r * std::sin(a));
    const uint64_t tree_seed = rng.next_u64();
    const double scale = rng.uniform(1.2, 1.7);
    if (off_routes(p, 4.0)) add_tree(scene, pal, ground(p.x(), p.y()), tree_seed, scale);
  }
  // Boulders near the track.
  const uint16_t rock = scene.add_material(material::concrete(seed + 40, 0.28));
  for (int k = 0; k < 6; ++k) {
    const Vector2d p(rng.uniform(-30.0, 40.0), rng.uniform(-20.0, 25.0));
    const double r = rng.uniform(0.3, 0.8);
    if (!off_routes(p, 2.0)) continue;
    scene.add(make_ellipsoid(ground(p.x(), p.y()) + Vector3d(0, 0, 0.2 * r), {r * 1.3, r, 0.8 * r}, rock));
  }
}

}  // namespace

std::unique_ptr<Scene> build_field_scene(uint64_t seed) {
  auto scene = std::make_unique<Scene>();
  scene->name = "field";
  const Palette pal = make_palette(*scene, seed);
  KeyedRng rng(hash_keys({seed, 0xF1E}));
  Terrain terrain{rng.uniform(0.0, 6.3), rng.uniform(0.0, 6.3), rng.uniform(0.0, 6.3), seed + 50};
  terrain.base = terrain(0.0, 0.0);
  const Shader grass = material::grass(seed + 51), dirt = material::dirt(seed + 52);
  const uint16_t ground = scene->add_material([grass, dirt](const SurfacePoint& s) {
    const double x = s.position.x(), y = s.position.y();
    const bool heap = (Vector2d(x, y) - kHeap).norm() < 7.0;
    return on_track(x, y) || heap ? dirt(s) : grass(s);
  });
  add_terrain(*scene, ground, terrain, -kHalf, -kHalf, kHalf, kHalf, 2.5);
  const uint16_t yellow = scene->add_material(material::paint(seed + 53, 0.5));
  add_excavator(*scene, pal, terrain, 2.2, yellow);
  add_far_objects(*scene, pal, terrain, seed);

  Illumination& light = scene->illumination;
  const double sun_az = rng.uniform(-2.5, -0.5), sun_el = rng.uniform(35.0, 60.0) * M_PI / 180.0;
  light.sun_direction = Vector3d(std::cos(sun_el) * std::cos(sun_az), std::cos(sun_el) * std::sin(sun_az), std::sin(sun_el));
  light.cloud_cover = rng.uniform(0.2, 0.6);
  light.seed = seed;
  scene->ground_height_m = terrain;
  scene->paths.walk = walk_route();
  scene->paths.loop = loop_route();
  scene->paths.spin_center = {0.0, 0.0};
  scene->paths.corner_radius_m = 3.0;
  scene->build_acceleration(4.0);
  return scene;
}

}  // namespace lvo::sim
