#pragma once
// Composite objects the scene builders place: trees, parked cars, street lamps, signs,
// benches, bollards, ground planes and terrain. Sizes are typical real ones, varied per seed.
#include <cstdint>
#include <functional>

#include <Eigen/Core>

#include "lvo/sim/scene.hpp"

namespace lvo::sim {

/// Materials shared by the objects of one scene.
struct Palette {
  uint16_t bark = 0, foliage = 0, glass = 0, rubber = 0, metal_dark = 0, metal_light = 0, retro_sign = 0,
           plate = 0, plastic_dark = 0, concrete = 0, wood = 0, car_cabin = 0;
  uint16_t car_paint[6] = {};
};
Palette make_palette(Scene& scene, uint64_t seed);

/// Tree at ground point `base`: trunk and one to three foliage crowns.
void add_tree(Scene& scene, const Palette& palette, const Eigen::Vector3d& base, uint64_t seed, double scale = 1.0);
/// Parked car (or van) standing on `ground_center`, its length along yaw.
void add_car(Scene& scene, const Palette& palette, const Eigen::Vector3d& ground_center, double yaw_rad, uint64_t seed);
/// Street lamp: 6 m pole, arm and head pointing along arm_yaw.
void add_street_lamp(Scene& scene, const Palette& palette, const Eigen::Vector3d& base, double arm_yaw_rad);
/// Traffic sign: post and a retroreflective plate facing along yaw.
void add_sign_post(Scene& scene, const Palette& palette, const Eigen::Vector3d& base, double yaw_rad);
void add_bench(Scene& scene, const Palette& palette, const Eigen::Vector3d& base, double yaw_rad);
void add_bollard(Scene& scene, const Palette& palette, const Eigen::Vector3d& base);
/// Rubbish bin / planter: a short cylinder.
void add_bin(Scene& scene, const Palette& palette, const Eigen::Vector3d& base);

/// Flat rectangle at height z (two triangles).
void add_flat_ground(Scene& scene, uint16_t material, double x0, double y0, double x1, double y1, double z);
/// Height field z = height(x, y) over a rectangle, triangulated every step_m.
void add_terrain(Scene& scene, uint16_t material, const std::function<double(double, double)>& height, double x0,
                 double y0, double x1, double y1, double step_m);

}  // namespace lvo::sim
