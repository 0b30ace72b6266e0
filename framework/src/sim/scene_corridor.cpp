// The office corridor: a 2.2 m wide ring corridor around a core of rooms, under a tiled
// ceiling with lamps. Plain walls, doors at a fixed pitch, baseboards, radiators under the
// south windows (through which the sun falls onto the floor): few, repetitive features.
#include <cmath>

#include "lvo/sim/random.hpp"
#include "lvo/sim/scene_builders.hpp"
#include "lvo/sim/scene_objects.hpp"
#include "lvo/sim/textures.hpp"

namespace lvo::sim {

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kOuterX = 20.0, kOuterY = 12.0;  // inner face of the outer walls
constexpr double kCoreX = 17.8, kCoreY = 9.8;     // face of the core
constexpr double kWall = 0.3, kCeiling = 2.8, kSlab = 0.3;
constexpr double kDoorPitch = 4.2, kWindowPitch = 3.6;

struct Materials {
  uint16_t wall, floor, ceiling, door, frame, baseboard, radiator, poster, lamp, metal, red, exterior_ground;
};

Materials make_materials(Scene& scene, uint64_t seed) {
  Materials m{};
  m.wall = scene.add_material(material::paint(seed + 1, 0.55));
  m.floor = scene.add_material(material::floor_tiles(seed + 2));
  const Shader tiles = material::ceiling_tiles(seed + 3), slab = material::concrete(seed + 4, 0.35);
  m.ceiling = scene.add_material([tiles, slab](const SurfacePoint& s) { return s.face == 4 ? tiles(s) : slab(s); });
  m.door = scene.add_material(material::wood(seed + 5, 0.22));
  m.frame = scene.add_material(material::paint(seed + 6, 0.45));
  m.baseboard = scene.add_material(material::uniform(0.08));
  m.radiator = scene.add_material([](const SurfacePoint& s) {
    return SurfaceSample{0.6 - 0.35 * texture::line_coverage(s.uv.x(), 0.06, 0.02, s.footprint_m)};  // ribs
  });
  m.poster = scene.add_material(material::poster(seed + 7));
  m.lamp = scene.add_material(material::lamp(180.0));
  m.metal = scene.add_material(material::paint(seed + 8, 0.4));
  m.red = scene.add_material(material::paint(seed + 9, 0.32));  // red paint at 865 nm
  m.exterior_ground = scene.add_material(material::grass(seed + 10));
  return m;
}

/// Adds a box given by its extent along a wall: `along` (u0..u1) on the wall running in x
/// (horizontal) or y, from the wall face at `face` out into the corridor by `depth` (sign =
/// direction into the corridor), z0..z1.
void wall_box(Scene& scene, bool runs_in_x, double face, double depth, double u0, double u1, double z0, double z1,
              uint16_t material) {
  const double a = std::min(face, face + depth), b = std::max(face, face + depth);
  if (runs_in_x)
    scene.add(make_box_between({u0, a, z0}, {u1, b, z1}, material));
  else
    scene.add(make_box_between({a, u0, z0}, {b, u1, z1}, material));
}

/// Doors, frames and name plates on one wall of the core; baseboard along it.
void add_core_wall_details(Scene& scene, const Materials& m, bool runs_in_x, double face, double out, double half,
                           KeyedRng& rng) {
  wall_box(scene, runs_in_x, face, out * 0.015, -half, half, 0.0, 0.1, m.baseboard);
  for (double u = -half + 2.0; u < half - 1.5; u += kDoorPitch) {
    if (rng.uniform() < 0.12) continue;  // a stretch of blank wall now and then
    wall_box(scene, runs_in_x, face, out * 0.06, u - 0.55, u + 0.55, 0.0, 2.15, m.frame);
    wall_box(scene, runs_in_x, face, out * 0.08, u - 0.47, u + 0.47, 0.0, 2.07, m.door);
    wall_box(scene, runs_in_x, face, out * 0.14, u + 0.3, u + 0.4, 1.0, 1.05, m.metal);  // handle
    if (rng.uniform() < 0.7) wall_box(scene, runs_in_x, face, out * 0.01, u + 0.7, u + 0.95, 1.4, 1.55, m.poster);
    if (rng.uniform() < 0.2) wall_box(scene, runs_in_x, face, out * 0.02, u + 1.3, u + 2.2, 1.1, 1.8, m.poster);
  }
}

/// The south wall with window openings (glass transmits: no geometry), sills, lintels and
/// radiators below each window.
void add_window_wall(Scene& scene, const Materials& m) {
  const double y0 = -kOuterY - kWall, y1 = -kOuterY;
  double x = -kOuterX - kWall;
  for (double c = -kOuterX + 1.8; c < kOuterX - 1.0; c += kWindowPitch) {
    const double w0 = c - 0.9, w1 = c + 0.9;
    scene.add(make_box_between({x, y0, 0.0}, {w0, y1, kCeiling}, m.wall));  // pier
    scene.add(make_box_between({w0, y0, 0.0}, {w1, y1, 0.9}, m.wall));     // below the sill
    scene.add(make_box_between({w0, y0, 2.3}, {w1, y1, kCeiling}, m.wall));  // lintel
    scene.add(make_box_between({w0, y1, 0.86}, {w1, y1 + 0.2, 0.9}, m.frame));  // sill board
    scene.add(make_box_between({c - 0.6, y1 + 0.03, 0.2}, {c + 0.6, y1 + 0.12, 0.7}, m.radiator));
    x = w1;
  }
  scene.add(make_box_between({x, y0, 0.0}, {kOuterX + kWall, y1, kCeiling}, m.wall));
  wall_box(scene, true, y1, 0.015, -kOuterX, kOuterX, 0.0, 0.1, m.baseboard);
}

void add_outer_walls(Scene& scene, const Materials& m, KeyedRng& rng) {
  scene.add(make_box_between({-kOuterX - kWall, kOuterY, 0}, {kOuterX + kWall, kOuterY + kWall, kCeiling}, m.wall));
  scene.add(make_box_between({-kOuterX - kWall, -kOuterY, 0}, {-kOuterX, kOuterY, kCeiling}, m.wall));
  scene.add(make_box_between({kOuterX, -kOuterY, 0}, {kOuterX + kWall, kOuterY, kCeiling}, m.wall));
  add_window_wall(scene, m);
  wall_box(scene, true, kOuterY, -0.015, -kOuterX, kOuterX, 0.0, 0.1, m.baseboard);
  wall_box(scene, false, -kOuterX, 0.015, -kOuterY, kOuterY, 0.0, 0.1, m.baseboard);
  wall_box(scene, false, kOuterX, -0.015, -kOuterY, kOuterY, 0.0, 0.1, m.baseboard);
  // Stairwell doors, notice boards and fire extinguishers on the blank outer walls.
  wall_box(scene, false, -kOuterX, 0.08, -0.6, 0.6, 0.0, 2.1, m.door);
  wall_box(scene, false, kOuterX, -0.08, -0.6, 0.6, 0.0, 2.1, m.door);
  for (double x = -kOuterX + 3.0; x < kOuterX - 3.0; x += 6.0 * rng.uniform(0.8, 1.3)) {
    if (rng.uniform() < 0.5) wall_box(scene, true, kOuterY, -0.02, x, x + 1.2, 1.0, 1.9, m.poster);
    else scene.add(make_cylinder({x, kOuterY - 0.12}, 0.08, 0.3, 0.9, m.red));
  }
}

void add_ceiling_and_lamps(Scene& scene, const Materials& m) {
  scene.add(make_box_between({-kOuterX - kWall, -kOuterY - kWall, kCeiling}, {kOuterX + kWall, kOuterY + kWall, kCeiling + kSlab},
                             m.ceiling));
  const double cx = 0.5 * (kOuterX + kCoreX), cy = 0.5 * (kOuterY + kCoreY);
  const auto lamp = [&](double x, double y, bool along_x) {
    const Vector3d h = along_x ? Vector3d(0.6, 0.15, 0.02) : Vector3d(0.15, 0.6, 0.02);
    scene.add(make_box({x, y, kCeiling - 0.02}, h, Eigen::Matrix3d::Identity(), m.lamp));
    scene.illumination.lamps.push_back({{x, y, kCeiling - 0.1}, 900.0});
  };
  for (double x = -kOuterX + 1.8; x < kOuterX - 1.0; x += 3.6)
    for (const double y : {-cy, cy}) lamp(x, y, true);
  for (double y = -kCoreY + 1.0; y < kCoreY - 0.5; y += 3.6)
    for (const double x : {-cx, cx}) lamp(x, y, false);
}

/// Something different at each corner of the ring: the few landmarks the corridor offers.
void add_corner_landmarks(Scene& scene, const Palette& pal, const Materials& m, uint64_t seed) {
  const double cx = kOuterX - 0.45, cy = kOuterY - 0.45;
  scene.add(make_cylinder({cx, cy}, 0.25, 0.0, 0.45, pal.plastic_dark));  // potted plant
  add_tree(scene, pal, {cx + 0.1, cy + 0.1, 0.45}, seed + 1, 0.22);
  scene.add(make_box_between({-cx - 0.25, cy - 0.25, 0}, {-cx + 0.25, cy + 0.25, 1.1}, m.metal));  // water cooler
  scene.add(make_cylinder({-cx, cy}, 0.14, 1.1, 1.5, pal.glass));
  add_bench(scene, pal, {-kOuterX + 0.35, -kOuterY + 3.0, 0.0}, M_PI / 2);
  scene.add(make_box_between({kOuterX - 0.7, -kOuterY + 0.1, 0}, {kOuterX - 0.1, -kOuterY + 0.7, 1.0}, m.frame));  // printer
}

/// What the south windows look out on: lawn, trees and another building.
void add_exterior(Scene& scene, const Palette& pal, const Materials& m, uint64_t seed) {
  add_flat_ground(scene, m.exterior_ground, -150, -150, 150, 150, -0.3);
  KeyedRng rng(hash_keys({seed, 0xE47}));
  for (int k = 0; k < 7; ++k)
    add_tree(scene, pal, {rng.uniform(-30.0, 30.0), rng.uniform(-30.0, -17.0), -0.3}, rng.next_u64(), rng.uniform(0.9, 1.4));
  material::FacadeStyle st;
  st.wall = material::FacadeStyle::Wall::Panels;
  st.wall_albedo = 0.4;
  st.ground_level_m = -0.3;
  scene.add(make_box_between({-40, -60, -0.5}, {40, -45, 14}, scene.add_material(material::facade(seed + 11, st))));
}

}  // namespace

std::unique_ptr<Scene> build_corridor_scene(uint64_t seed) {
  auto scene = std::make_unique<Scene>();
  scene->name = "corridor";
  const Palette pal = make_palette(*scene, seed);
  const Materials m = make_materials(*scene, seed);
  KeyedRng rng(hash_keys({seed, 0xC0DE}));
  add_flat_ground(*scene, m.floor, -kOuterX - kWall, -kOuterY - kWall, kOuterX + kWall, kOuterY + kWall, 0.0);
  scene->add(make_box_between({-kCoreX, -kCoreY, 0}, {kCoreX, kCoreY, kCeiling}, m.wall));
  add_core_wall_details(*scene, m, true, -kCoreY, -1.0, kCoreX, rng);
  add_core_wall_details(*scene, m, true, kCoreY, 1.0, kCoreX, rng);
  add_core_wall_details(*scene, m, false, -kCoreX, -1.0, kCoreY, rng);
  add_core_wall_details(*scene, m, false, kCoreX, 1.0, kCoreY, rng);
  add_outer_walls(*scene, m, rng);
  add_ceiling_and_lamps(*scene, m);
  add_corner_landmarks(*scene, pal, m, seed);
  add_exterior(*scene, pal, m, seed);

  Illumination& light = scene->illumination;
  light.sun_direction = Vector3d(0.25, -0.8, 0.55).normalized();  // low sun from the south, into the windows
  light.bounce_photons = 5.0;
  light.seed = seed;
  const double cx = 0.5 * (kOuterX + kCoreX), cy = 0.5 * (kOuterY + kCoreY);
  scene->paths.walk = {{6, -cy}, {-cx, -cy}, {-cx, cy}, {cx, cy}, {cx, -cy}};
  scene->paths.loop = {{-6, -cy}, {cx, -cy}, {cx, cy}, {-cx, cy}, {-cx, -cy}};
  scene->paths.spin_center = {0.0, -cy};
  scene->paths.corner_radius_m = 0.8;
  scene->build_acceleration(1.0);
  return scene;
}

}  // namespace lvo::sim
