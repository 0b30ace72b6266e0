#include "lvo/sim/scene_objects.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "lvo/sim/random.hpp"
#include "lvo/sim/textures.hpp"

namespace lvo::sim {

using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

/// A point given in an object's frame (x along yaw, y left, z up) in the world.
Vector3d place(const Vector3d& origin, double yaw, double x, double y, double z) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return origin + Vector3d(c * x - s * y, s * x + c * y, z);
}

/// Car cabin: windows all round, with pillars and a roof.
Shader car_cabin_shader() {
  return [](const SurfacePoint& s) {
    if (s.face >= 4) return SurfaceSample{0.3};  // roof
    const double u = s.uv.x(), v = s.uv.y(), f = s.footprint_m;
    const double window = (1.0 - texture::line_coverage(u, 0.85, 0.12, f)) * texture::interval_coverage(v, 0.08, 0.46, f);
    return blend(SurfaceSample{0.3}, SurfaceSample{0.03, 0.0, 0.15}, window);
  };
}

}  // namespace

Palette make_palette(Scene& scene, uint64_t seed) {
  Palette p;
  p.bark = scene.add_material(material::bark(seed + 1));
  p.foliage = scene.add_material(material::foliage(seed + 2));
  p.glass = scene.add_material(material::glass());
  p.rubber = scene.add_material(material::uniform(0.04));
  p.metal_dark = scene.add_material(material::paint(seed + 3, 0.12));
  p.metal_light = scene.add_material(material::paint(seed + 4, 0.45));
  p.retro_sign = scene.add_material(material::retro_sign(seed + 5));
  // Number plates are retroreflective, with dark characters.
  p.plate = scene.add_material([](const SurfacePoint& s) {
    const double f = s.footprint_m;
    const double ink = texture::line_coverage(s.uv.x(), 0.07, 0.03, f) * texture::interval_coverage(s.uv.y(), 0.02, 0.09, f);
    return blend(SurfaceSample{0.6, 40.0}, SurfaceSample{0.05}, ink);
  });
  p.plastic_dark = scene.add_material(material::paint(seed + 6, 0.08));
  p.concrete = scene.add_material(material::concrete(seed + 7));
  p.wood = scene.add_material(material::wood(seed + 8));
  p.car_cabin = scene.add_material(car_cabin_shader());
  // Car paints at 865 nm: black, dark grey, red, blue, silver, white.
  const double paints[6] = {0.05, 0.15, 0.35, 0.25, 0.45, 0.7};
  for (int i = 0; i < 6; ++i) p.car_paint[i] = scene.add_material(material::paint(seed + 20 + i, paints[i]));
  return p;
}

void add_tree(Scene& scene, const Palette& pal, const Vector3d& base, uint64_t seed, double scale) {
  KeyedRng rng(hash_keys({seed, 0x7EE}));
  const double trunk_h = scale * rng.uniform(2.2, 3.6), trunk_r = scale * rng.uniform(0.1, 0.22);
  scene.add(make_cylinder(base.head<2>(), trunk_r, base.z() - 0.2, base.z() + trunk_h + 0.5, pal.bark));
  const int crowns = 1 + static_cast<int>(rng.uniform(0.0, 2.99));
  for (int c = 0; c < crowns; ++c) {
    const double rxy = scale * rng.uniform(1.3, 2.4), rz = scale * rng.uniform(1.2, 2.2);
    const Vector3d center = base + Vector3d(rng.uniform(-0.6, 0.6) * scale, rng.uniform(-0.6, 0.6) * scale,
                                            trunk_h + rz * rng.uniform(0.6, 0.9));
    scene.add(make_ellipsoid(center, {rxy * rng.uniform(0.85, 1.15), rxy * rng.uniform(0.85, 1.15), rz}, pal.foliage,
                             rng.uniform(0.3, 0.6)));
  }
}

void add_car(Scene& scene, const Palette& pal, const Vector3d& g, double yaw, uint64_t seed) {
  KeyedRng rng(hash_keys({seed, 0xCA4}));
  const bool van = rng.uniform() < 0.18;
  const double length = van ? rng.uniform(4.8, 5.4) : rng.uniform(3.8, 4.8);
  const double width = van ? 1.95 : rng.uniform(1.7, 1.9);
  const double clearance = van ? 0.32 : rng.uniform(0.18, 0.3);
  const double body_top = van ? 1.2 : rng.uniform(0.85, 1.05);
  const double roof = van ? rng.uniform(1.9, 2.3) : body_top + rng.uniform(0.42, 0.6);
  const uint16_t paint = pal.car_paint[static_cast<int>(rng.uniform(0.0, 5.999))];
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  const auto box = [&](double x, double y, double z0, double z1, double hx, double hy, uint16_t m) {
    scene.add(make_box(place(g, yaw, x, y, 0.5 * (z0 + z1)), {hx, hy, 0.5 * (z1 - z0)}, R, m));
  };
  box(0, 0, clearance, body_top, 0.5 * length, 0.5 * width, paint);
  const double cabin_len = van ? 0.8 * length : rng.uniform(0.5, 0.6) * length;
  const double cabin_x = van ? -0.08 * length : -0.05 * length;
  box(cabin_x, 0, body_top, roof, 0.5 * cabin_len, 0.5 * width - 0.08, pal.car_cabin);
  for (const double sx : {-1.0, 1.0})
    for (const double sy : {-1.0, 1.0})
      box(sx * (0.5 * length - 0.75), sy * (0.5 * width - 0.12), 0.0, 0.64, 0.32, 0.13, pal.rubber);
  for (const double sx : {-1.0, 1.0})
    box(sx * (0.5 * length + 0.01), 0, clearance + 0.2, clearance + 0.31, 0.012, 0.26, pal.plate);
}

void add_street_lamp(Scene& scene, const Palette& pal, const Vector3d& base, double arm_yaw) {
  scene.add(make_cylinder(base.head<2>(), 0.08, base.z() - 0.2, base.z() + 6.2, pal.metal_dark));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(arm_yaw, Vector3d::UnitZ()).toRotationMatrix();
  scene.add(make_box(place(base, arm_yaw, 0.6, 0, 6.1), {0.6, 0.04, 0.04}, R, pal.metal_dark));
  scene.add(make_box(place(base, arm_yaw, 1.2, 0, 6.0), {0.3, 0.15, 0.08}, R, pal.metal_light));
}

void add_sign_post(Scene& scene, const Palette& pal, const Vector3d& base, double yaw) {
  scene.add(make_cylinder(base.head<2>(), 0.035, base.z() - 0.2, base.z() + 2.9, pal.metal_light));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  scene.add(make_box(place(base, yaw, 0.05, 0, 2.55), {0.015, 0.32, 0.32}, R, pal.retro_sign));
}

void add_bench(Scene& scene, const Palette& pal, const Vector3d& base, double yaw) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  scene.add(make_box(place(base, yaw, 0, 0, 0.45), {0.9, 0.22, 0.03}, R, pal.wood));
  scene.add(make_box(place(base, yaw, 0, -0.2, 0.75), {0.9, 0.03, 0.2}, R, pal.wood));
  for (const double x : {-0.75, 0.75}) scene.add(make_box(place(base, yaw, x, 0, 0.21), {0.04, 0.2, 0.21}, R, pal.metal_dark));
}

void add_bollard(Scene& scene, const Palette& pal, const Vector3d& base) {
  scene.add(make_cylinder(base.head<2>(), 0.1, base.z() - 0.1, base.z() + 0.9, pal.metal_dark));
}

void add_bin(Scene& scene, const Palette& pal, const Vector3d& base) {
  scene.add(make_cylinder(base.head<2>(), 0.3, base.z() - 0.1, base.z() + 0.95, pal.plastic_dark));
}

void add_flat_ground(Scene& scene, uint16_t material, double x0, double y0, double x1, double y1, double z) {
  scene.add(make_triangle({x0, y0, z}, {x1, y0, z}, {x1, y1, z}, material));
  scene.add(make_triangle({x0, y0, z}, {x1, y1, z}, {x0, y1, z}, material));
}

void add_terrain(Scene& scene, uint16_t material, const std::function<double(double, double)>& height, double x0,
                 double y0, double x1, double y1, double step_m) {
  const int nx = std::max(1, static_cast<int>(std::ceil((x1 - x0) / step_m)));
  const int ny = std::max(1, static_cast<int>(std::ceil((y1 - y0) / step_m)));
  const auto vertex = [&](int i, int j) {
    const double x = x0 + (x1 - x0) * i / nx, y = y0 + (y1 - y0) * j / ny;
    return Vector3d(x, y, height(x, y));
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Vector3d a = vertex(i, j), b = vertex(i + 1, j), c = vertex(i + 1, j + 1), d = vertex(i, j + 1);
      scene.add(make_triangle(a, b, c, material));
      scene.add(make_triangle(a, c, d, material));
    }
}

}  // namespace lvo::sim
