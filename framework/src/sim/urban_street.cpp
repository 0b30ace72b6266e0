// Street furniture of the urban scene: trees and lamps along the kerbs, parked cars in the
// parking lanes, signs at the corners, a bus shelter, and the plaza's benches, planters and
// bollards. Nothing is placed on the routes the trajectories walk.
#include <cmath>

#include "lvo/sim/random.hpp"
#include "lvo/sim/rounded_path.hpp"
#include "lvo/sim/scene_objects.hpp"
#include "urban_layout.hpp"

namespace lvo::sim::urban {

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

struct Routes {
  std::vector<Vector2d> walk = walk_route(), loop = loop_route();
  bool clear(const Vector2d& p, double margin) const {
    return distance_to_polyline(walk, p) > margin && distance_to_polyline(loop, p) > margin;
  }
};

/// Calls place(point, along_yaw) every `spacing` (jittered) on a line parallel to each of the
/// four kerbs of block (i, j), `inset` metres inside the kerb.
template <class Place>
void along_kerbs(int i, int j, double inset, double spacing, KeyedRng& rng, Place&& place) {
  const Vector2d c = block_center(i, j);
  const double hx = kBlockHalfX - inset, hy = kBlockHalfY - inset;
  for (int side = 0; side < 4; ++side) {
    const bool horizontal = side < 2;
    const double half = horizontal ? hx : hy;
    for (double t = -half + 0.5 * spacing; t < half - 1.0; t += spacing * rng.uniform(0.8, 1.2)) {
      const Vector2d p = horizontal ? Vector2d(c.x() + t, c.y() + (side == 0 ? -hy : hy))
                                    : Vector2d(c.x() + (side == 2 ? -hx : hx), c.y() + t);
      place(p, horizontal ? 0.0 : M_PI / 2, side);
    }
  }
}

void add_kerb_trees_and_lamps(Scene& scene, const Palette& pal, const Routes& routes, uint64_t seed) {
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j) {
      KeyedRng rng(hash_keys({seed, 0x7A1, uint64_t(i + 5), uint64_t(j + 5)}));
      along_kerbs(i, j, 1.2, 8.5, rng, [&](const Vector2d& p, double, int) {
        if (rng.uniform() < 0.35 || !routes.clear(p, 1.0)) return;
        add_tree(scene, pal, {p.x(), p.y(), kKerb}, rng.next_u64(), rng.uniform(0.8, 1.2));
      });
      along_kerbs(i, j, 0.6, 24.0, rng, [&](const Vector2d& p, double, int side) {
        if (!routes.clear(p, 0.8)) return;
        static constexpr double kArmOverRoad[4] = {-M_PI / 2, M_PI / 2, M_PI, 0.0};  // per kerb side
        add_street_lamp(scene, pal, {p.x(), p.y(), kKerb}, kArmOverRoad[side]);
      });
    }
}

/// Cars in the parking lanes (3.9 m either side of a road's centre), 60 % of the bays taken.
void add_parked_cars(Scene& scene, const Palette& pal, const Routes& routes, uint64_t seed) {
  KeyedRng rng(hash_keys({seed, 0xCA45}));
  const auto park_along = [&](bool horizontal, double centre) {
    const double span = horizontal ? 1.5 * kPitchX : 1.5 * kPitchY;
    const double cross = horizontal ? 0.5 * kPitchX : 0.5 * kPitchY;
    for (const double lane : {-3.9, 3.9})
      for (double u = -span + 2.75; u < span - 2.75; u += 5.5) {
        if (std::abs(std::abs(u) - cross) < 10.5) continue;  // no parking near intersections
        if (rng.uniform() > 0.6) continue;
        const Vector2d p = horizontal ? Vector2d(u + rng.uniform(-0.4, 0.4), centre + lane)
                                      : Vector2d(centre + lane, u + rng.uniform(-0.4, 0.4));
        if (!routes.clear(p, 3.2)) continue;
        const double yaw = (horizontal ? 0.0 : M_PI / 2) + (rng.uniform() < 0.5 ? M_PI : 0.0) + rng.uniform(-0.03, 0.03);
        add_car(scene, pal, {p.x(), p.y(), 0.0}, yaw, rng.next_u64());
      }
  };
  for (const double yc : {-0.5 * kPitchY, 0.5 * kPitchY}) park_along(true, yc);
  for (const double xc : {-0.5 * kPitchX, 0.5 * kPitchX}) park_along(false, xc);
}

void add_corner_signs(Scene& scene, const Palette& pal, const Routes& routes) {
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j) {
      const Vector2d c = block_center(i, j);
      for (const double sx : {-1.0, 1.0})
        for (const double sy : {-1.0, 1.0}) {
          const Vector2d p(c.x() + sx * (kBlockHalfX - 0.5), c.y() + sy * (kBlockHalfY - 2.5));
          if (routes.clear(p, 0.8)) add_sign_post(scene, pal, {p.x(), p.y(), kKerb}, sx > 0 ? 0.0 : M_PI);
        }
    }
}

void add_bus_shelter(Scene& scene, const Palette& pal) {
  const double y = kPitchY - kBlockHalfY + 3.4, x = -14.0, z = kKerb;  // off the routes
  scene.add(make_box_between({x - 2.0, y, z}, {x + 2.0, y + 0.04, z + 2.3}, pal.glass));
  scene.add(make_box_between({x - 2.1, y - 1.5, z + 2.3}, {x + 2.1, y + 0.1, z + 2.45}, pal.metal_light));
  for (const double px : {x - 2.05, x + 2.05}) scene.add(make_box_between({px - 0.04, y - 0.04, z}, {px + 0.04, y + 0.08, z + 2.3}, pal.metal_dark));
  scene.add(make_box_between({x - 0.8, y - 1.45, z}, {x + 0.8, y - 1.35, z + 2.3}, pal.glass));  // advert panel frame
  add_bench(scene, pal, {x, y - 0.5, z}, 0.0);
}

void add_plaza_furniture(Scene& scene, const Palette& pal, const Routes& routes, uint64_t seed) {
  KeyedRng rng(hash_keys({seed, 0x91A2}));
  const double z = kPlazaTop;
  const uint16_t planter = scene.add_material(material::concrete(seed + 400, 0.4));
  for (const Vector2d& p : {Vector2d(-16.0, -6.0), Vector2d(-1.0, -3.0), Vector2d(10.0, -9.0), Vector2d(18.0, -4.0)}) {
    if (!routes.clear(p, 2.0)) continue;
    scene.add(make_box_between({p.x() - 1.2, p.y() - 1.2, z}, {p.x() + 1.2, p.y() + 1.2, z + 0.5}, planter));
    add_tree(scene, pal, {p.x(), p.y(), z + 0.5}, rng.next_u64(), 0.9);
  }
  for (const Vector2d& p : {Vector2d(-12.0, -3.5), Vector2d(4.0, -11.0), Vector2d(12.0, -3.0)})
    if (routes.clear(p, 1.5)) add_bench(scene, pal, {p.x(), p.y(), z}, rng.uniform() < 0.5 ? 0.0 : M_PI);
  for (double x = -8.0; x < 13.5; x += 2.0)
    if (routes.clear({x, -14.6}, 0.8)) add_bollard(scene, pal, {x, -14.6, z});
  if (routes.clear({6.0, -5.5}, 2.0)) {  // a sculpture: plinth and a polished ellipsoid
    scene.add(make_box_between({5.4, -6.1, z}, {6.6, -4.9, z + 1.0}, pal.concrete));
    scene.add(make_ellipsoid({6.0, -5.5, z + 1.9}, {0.5, 0.7, 0.9}, pal.metal_light));
  }
  for (const Vector2d& p : {Vector2d(-13.0, -2.5), Vector2d(13.0, -2.0)})
    if (routes.clear(p, 1.0)) add_bin(scene, pal, {p.x(), p.y(), z});
}

}  // namespace

void add_street_furniture(Scene& scene, const Palette& palette, uint64_t seed) {
  const Routes routes;
  add_kerb_trees_and_lamps(scene, palette, routes, seed);
  add_parked_cars(scene, palette, routes, seed);
  add_corner_signs(scene, palette, routes);
  add_bus_shelter(scene, palette);
  add_plaza_furniture(scene, palette, routes, seed);
}

}  // namespace lvo::sim::urban
