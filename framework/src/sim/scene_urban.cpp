// The urban scene: ground with road markings, raised sidewalks, buildings with textured
// facades, the plaza with its ramp and stairs; street furniture is in urban_street.cpp.
#include <cmath>

#include <Eigen/Geometry>

#include "lvo/sim/random.hpp"
#include "lvo/sim/scene_builders.hpp"
#include "lvo/sim/scene_objects.hpp"
#include "urban_layout.hpp"

namespace lvo::sim {

namespace urban {
void add_street_furniture(Scene& scene, const Palette& palette, uint64_t seed);
}

namespace {

using Eigen::Vector3d;
using namespace urban;

/// Top face with one shader, side faces with another (sidewalk tops and kerbs, plaza and walls).
Shader top_and_sides(Shader top, Shader sides) {
  return [top = std::move(top), sides = std::move(sides)](const SurfacePoint& s) {
    return s.face == 5 ? top(s) : sides(s);
  };
}

void add_ground(Scene& scene, uint64_t seed) {
  const Shader road = material::asphalt(seed + 100);
  const Shader lawn = material::grass(seed + 101);
  const uint16_t ground = scene.add_material([road, lawn](const SurfacePoint& s) {
    const double x = s.position.x(), y = s.position.y();
    if (std::abs(x) > 1.5 * kPitchX || std::abs(y) > 1.5 * kPitchY) return lawn(s);  // beyond the town
    // Road paint: titanium white with glass beads, a little retroreflective.
    return blend(road(s), SurfaceSample{0.62, 1.5}, road_paint(x, y, s.footprint_m));
  });
  add_flat_ground(scene, ground, -kWorldHalf, -kWorldHalf, kWorldHalf, kWorldHalf, 0.0);
}

material::FacadeStyle random_style(KeyedRng& rng) {
  material::FacadeStyle st;
  const double w = rng.uniform();
  st.wall = w < 0.45 ? material::FacadeStyle::Wall::Brick
                     : (w < 0.8 ? material::FacadeStyle::Wall::Plaster : material::FacadeStyle::Wall::Panels);
  st.wall_albedo = st.wall == material::FacadeStyle::Wall::Brick ? rng.uniform(0.2, 0.34) : rng.uniform(0.3, 0.6);
  st.floor_height_m = rng.uniform(3.0, 3.6);
  st.window_pitch_m = rng.uniform(2.4, 3.8);
  st.window_width_m = std::min(st.window_pitch_m - 0.6, rng.uniform(1.0, 2.0));
  st.window_height_m = rng.uniform(1.3, 1.9);
  st.sill_height_m = rng.uniform(0.7, 1.0);
  st.ground_level_m = kKerb;
  st.shop_front = rng.uniform() < 0.5;
  return st;
}

/// One building on [x0, x1] x [y0, y1] of the lot, with its awning and shop sign.
void add_building(Scene& scene, const Palette& pal, double x0, double x1, double y0, double y1, uint64_t seed) {
  KeyedRng rng(hash_keys({seed, 0xB1D}));
  const material::FacadeStyle st = random_style(rng);
  const int floors = 2 + static_cast<int>(rng.uniform(0.0, 6.99));
  const double height = floors * st.floor_height_m + rng.uniform(0.3, 1.2);
  const uint16_t facade = scene.add_material(material::facade(seed, st));
  scene.add(make_box_between({x0, y0, -0.5}, {x1, y1, height}, facade));
  if (!st.shop_front) return;
  // Awning over the shop window on the street faces, and a sign board above it.
  const uint16_t sign = scene.add_material(material::poster(seed + 1));
  const double w = x1 - x0, ax = x0 + rng.uniform(0.1, 0.4) * w, aw = std::min(rng.uniform(3.0, 6.0), 0.5 * w);
  for (const double face_y : {y0, y1}) {
    const double out = face_y == y0 ? -1.0 : 1.0;
    if (rng.uniform() < 0.6)
      scene.add(make_box_between({ax, std::min(face_y, face_y + out * 1.3), kKerb + 2.8},
                                 {ax + aw, std::max(face_y, face_y + out * 1.3), kKerb + 2.9}, pal.metal_light));
    scene.add(make_box_between({ax, std::min(face_y, face_y + out * 0.12), kKerb + 3.05},
                               {ax + aw, std::max(face_y, face_y + out * 0.12), kKerb + 3.7}, sign));
  }
}

/// The lot of block (i, j): 2-4 buildings side by side, with setbacks and the odd alley.
void add_block_buildings(Scene& scene, const Palette& pal, int i, int j, double y_from, double y_to, uint64_t seed) {
  KeyedRng rng(hash_keys({seed, 0xB10C, uint64_t(i + 5), uint64_t(j + 5)}));
  const Eigen::Vector2d c = block_center(i, j);
  double x = -kLotHalfX;
  int n = 0;
  while (x < kLotHalfX - 1.0) {
    double width = rng.uniform(8.0, 18.0);
    if (kLotHalfX - (x + width) < 8.0) width = kLotHalfX - x;  // no sliver at the end
    const double south_setback = rng.uniform() < 0.4 ? rng.uniform(0.3, 1.5) : 0.0;
    const double north_setback = rng.uniform() < 0.4 ? rng.uniform(0.3, 1.5) : 0.0;
    add_building(scene, pal, c.x() + x, c.x() + x + width, c.y() + y_from + south_setback, c.y() + y_to - north_setback,
                 hash_keys({seed, uint64_t(i + 5), uint64_t(j + 5), uint64_t(n++)}));
    x += width;
    if (rng.uniform() < 0.25) x += rng.uniform(2.0, 3.5);  // an alley
  }
}

void add_sidewalks(Scene& scene, uint64_t seed) {
  const uint16_t sidewalk = scene.add_material(
      top_and_sides(material::paving(seed + 200, 0.5, 0.3), material::concrete(seed + 201, 0.42)));
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j) {
      const Eigen::Vector2d c = block_center(i, j);
      scene.add(make_box_between({c.x() - kBlockHalfX, c.y() - kBlockHalfY, -0.3},
                                 {c.x() + kBlockHalfX, c.y() + kBlockHalfY, kKerb}, sidewalk));
    }
}

/// Plaza, ramp (with its side wall and handrail) and stairs of the central block.
void add_plaza(Scene& scene, const Palette& pal, uint64_t seed) {
  const uint16_t plaza = scene.add_material(
      top_and_sides(material::paving(seed + 300, 0.6, 0.34), material::concrete(seed + 301, 0.3)));
  const double top = kPlazaTop, s = -kLotHalfY;
  scene.add(make_box_between({-kLotHalfX, kRampNorth, 0}, {kLotHalfX, kPlazaNorth, top}, plaza));
  scene.add(make_box_between({kRampEast, s, 0}, {kStairsWest, kRampNorth, top}, plaza));
  scene.add(make_box_between({kStairsEast, s, 0}, {kLotHalfX, kRampNorth, top}, plaza));
  // Ramp surface and its triangular side wall facing the sidewalk.
  const uint16_t ramp = scene.add_material(material::concrete(seed + 302, 0.36));
  const Vector3d a(kRampWest, s, kKerb), b(kRampEast, s, top), c(kRampEast, kRampNorth, top), d(kRampWest, kRampNorth, kKerb);
  scene.add(make_triangle(a, b, c, ramp));
  scene.add(make_triangle(a, c, d, ramp));
  scene.add(make_triangle(a, b, {kRampEast, s, kKerb}, plaza));
  const double slope = std::atan2(top - kKerb, kRampEast - kRampWest);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(-slope, Vector3d::UnitY()).toRotationMatrix();
  const Vector3d mid(0.5 * (kRampWest + kRampEast), s + 0.05, 0.5 * (kKerb + top) + 0.9);
  scene.add(make_box(mid, {0.5 * (kRampEast - kRampWest) / std::cos(slope), 0.025, 0.025}, R, pal.metal_light));
  for (int k = 0; k <= 4; ++k) {
    const double x = kRampWest + 0.5 + k * (kRampEast - kRampWest - 1.0) / 4;
    const double z = kKerb + (top - kKerb) * (x - kRampWest) / (kRampEast - kRampWest);
    scene.add(make_cylinder({x, s + 0.05}, 0.025, z, z + 0.9, pal.metal_light));
  }
  // Stairs: each step a box from the road level to its tread.
  const uint16_t steps = scene.add_material(material::concrete(seed + 303, 0.38));
  for (int k = 0; k < kStairsSteps; ++k) {
    const double z = kKerb + (top - kKerb) * (k + 1) / kStairsSteps;
    scene.add(make_box_between({kStairsWest, s + k * kStairsTread, 0}, {kStairsEast, kRampNorth, z}, steps));
  }
}

}  // namespace

std::unique_ptr<Scene> build_urban_scene(uint64_t seed) {
  auto scene = std::make_unique<Scene>();
  scene->name = "urban";
  const Palette pal = make_palette(*scene, seed);
  add_ground(*scene, seed);
  add_sidewalks(*scene, seed);
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j) {
      if (i == 0 && j == 0) continue;
      add_block_buildings(*scene, pal, i, j, -kLotHalfY, kLotHalfY, seed);
    }
  add_block_buildings(*scene, pal, 0, 0, kPlazaNorth, kLotHalfY, seed);  // north half; the plaza is south
  add_plaza(*scene, pal, seed);
  urban::add_street_furniture(*scene, pal, seed);

  KeyedRng rng(hash_keys({seed, 0x5C7}));
  Illumination& light = scene->illumination;
  const double sun_az = rng.uniform(-2.6, -0.6), sun_el = rng.uniform(30.0, 55.0) * M_PI / 180.0;
  light.sun_direction = Vector3d(std::cos(sun_el) * std::cos(sun_az), std::cos(sun_el) * std::sin(sun_az), std::sin(sun_el));
  light.cloud_cover = rng.uniform(0.15, 0.5);
  light.seed = seed;
  scene->ground_height_m = ground_height;
  scene->paths.walk = walk_route();
  scene->paths.loop = loop_route();
  scene->paths.spin_center = {3.0, -8.0};
  scene->paths.corner_radius_m = 2.0;
  scene->build_acceleration(2.0);
  return scene;
}

}  // namespace lvo::sim
