// The hallway: a long, straight hospital/office corridor that is featureless in geometry and
// textured for the images. Its cross-section is the same everywhere: two flat walls, a flat floor
// and a flat ceiling, nothing that protrudes or recedes (doors, posters, paint patches, signs and
// the lamps are all flush: they exist only in the materials). The end walls are 200 m from the
// middle, beyond the sensor's 150 m maximum range (RadiometryParams::max_range_m) from every
// point of the routes (|x| <= 40 m), and the side walls return only up to ~20 m at grazing
// incidence, so the geometry constrains every motion but the one along the corridor (x): the case
// where geometry-only registration (ICP, point-to-plane) slides, and only the image texture
// (intensity and near-IR) can say how far the sensor moved.
#include <algorithm>
#include <cmath>

#include "lvo/sim/random.hpp"
#include "lvo/sim/scene_builders.hpp"
#include "lvo/sim/textures.hpp"

namespace lvo::sim {

namespace {

using Eigen::Vector3d;
using texture::cell_random;
using texture::interval_coverage;

constexpr double kHalfLength = 200.0;  // end walls at x = +-200 m
constexpr double kHalfWidth = 1.2;     // inner wall faces at y = +-1.2 m (2.4 m wide)
constexpr double kCeiling = 2.7;       // ceiling face at z = 2.7 m, floor at z = 0
constexpr double kWall = 0.3, kSlab = 0.3;
constexpr double kBay = 3.0;           // the walls' decoration is laid out in bays of 3 m
constexpr double kLampPitch = 3.6;     // flush ceiling lamps on the centre line
constexpr double kLampEmission = 180.0, kLampPhotonsAt1m = 900.0;

/// Box-filtered coverage of the rectangle [x0, x1] x [z0, z1] at (x, z).
double rect(double x, double z, double x0, double x1, double z0, double z1, double f) {
  return interval_coverage(x, x0, x1, f) * interval_coverage(z, z0, z1, f);
}

/// The wall's albedo at along-corridor x and height z on the wall at side (0: y < 0, 1: y > 0).
/// Plain paint with a darker dado band and a painted skirting; per 3 m bay, by seed: a flush door
/// in wood-coloured paint with a darker frame band and a handle plate, a poster, a wayfinding
/// stripe in a different paint, or blank wall.
SurfaceSample wall_sample(uint64_t seed, const Shader& poster, const SurfacePoint& s, int side) {
  const double x = s.position.x(), z = s.position.z(), f = s.footprint_m;
  const double paint = 0.58 * (0.94 + 0.12 * texture::value_noise(seed + side, x * 1.5, z * 1.5, f * 1.5));
  double a = paint;
  a += interval_coverage(z, 0.0, 1.0, f) * (0.42 - a);   // dado band
  a += interval_coverage(z, 0.0, 0.1, f) * (0.10 - a);   // skirting (painted, flush)
  const double bay = std::floor(x / kBay);
  // A feature reaches into the neighbouring bays by at most 1.2 m, so the two bays around x decide.
  for (const double b : {bay - 1.0, bay, bay + 1.0}) {
    const auto i = static_cast<int64_t>(b);
    const double kind = cell_random(seed + 11, i, side), where = cell_random(seed + 12, i, side);
    const double x0 = b * kBay + 0.3 + 1.4 * where;  // left edge of the feature in this bay
    if (kind < 0.40) {  // flush door: frame band, leaf, handle plate, a name plate beside it
      const double frame = rect(x, z, x0 - 0.06, x0 + 1.06, 0.0, 2.11, f);
      a += frame * (0.30 - a);
      const double leaf = rect(x, z, x0, x0 + 1.0, 0.0, 2.05, f);
      const double grain = 0.9 + 0.2 * texture::value_noise(seed + 13, x * 1.5, z * 20.0, f * 20.0);
      const double tone = 0.16 + 0.12 * cell_random(seed + 14, i, side);  // doors differ in paint
      a += leaf * (tone * grain - a);
      a += rect(x, z, x0 + 0.82, x0 + 0.92, 0.95, 1.15, f) * (0.65 - a);   // handle plate
      a += rect(x, z, x0 + 1.2, x0 + 1.45, 1.45, 1.6, f) * (0.85 - a);     // name plate
    } else if (kind < 0.70) {  // poster / notice board
      const double w = 0.5 + 0.5 * cell_random(seed + 15, i, side);
      const double cover = rect(x, z, x0, x0 + w, 1.15, 1.15 + 1.4 * w, f);
      if (cover > 0) {
        SurfacePoint p = s;
        p.uv = Eigen::Vector2d(x - x0, z - 1.15);
        a += cover * (poster(p).albedo - a);
      }
    } else if (kind < 0.85) {  // wayfinding stripe / paint patch at hip height
      const double len = 0.8 + 1.6 * cell_random(seed + 16, i, side);
      const double z0 = 0.9 + 0.6 * cell_random(seed + 17, i, side);
      const double tone = cell_random(seed + 18, i, side) < 0.5 ? 0.15 : 0.82;
      a += rect(x, z, x0 - 0.4, x0 - 0.4 + len, z0, z0 + 0.12, f) * (tone - a);
    }
  }
  return SurfaceSample{std::clamp(a, 0.0, 1.0)};
}

/// Ceiling: acoustic tiles on a 0.6 m grid with flush lamp diffusers (1.2 x 0.3 m) every 3.6 m
/// on the centre line, and a dark ventilation grille (flush) half-way between two lamps.
SurfaceSample ceiling_sample(const Shader& tiles, const SurfacePoint& s) {
  const double x = s.position.x(), y = s.position.y(), f = s.footprint_m;
  SurfaceSample out = tiles(s);
  const double c = std::round(x / kLampPitch) * kLampPitch;           // nearest lamp
  const double g = (std::floor(x / kLampPitch) + 0.5) * kLampPitch;    // nearest grille
  const double grille = rect(x, y, g - 0.3, g + 0.3, -0.3, 0.3, f);
  out.albedo += grille * (0.12 - out.albedo);
  const double lamp = rect(x, y, c - 0.6, c + 0.6, -0.15, 0.15, f);
  if (lamp > 0) out = blend(out, SurfaceSample{0.75, 0.0, 0.75, kLampEmission}, lamp);
  return out;
}

}  // namespace

std::unique_ptr<Scene> build_hallway_scene(uint64_t seed) {
  auto scene = std::make_unique<Scene>();
  scene->name = "hallway";
  const Shader poster = material::poster(seed + 7), tiles = material::ceiling_tiles(seed + 3);
  const uint16_t floor = scene->add_material(material::floor_tiles(seed + 2));
  const uint16_t wall_s = scene->add_material([seed, poster](const SurfacePoint& s) { return wall_sample(seed, poster, s, 0); });
  const uint16_t wall_n = scene->add_material([seed, poster](const SurfacePoint& s) { return wall_sample(seed, poster, s, 1); });
  const uint16_t ceiling = scene->add_material([tiles](const SurfacePoint& s) { return ceiling_sample(tiles, s); });
  const uint16_t end_wall = scene->add_material(material::paint(seed + 8, 0.5));

  const double L = kHalfLength, W = kHalfWidth;
  scene->add(make_box_between({-L, -W, -kSlab}, {L, W, 0.0}, floor));
  scene->add(make_box_between({-L, -W - kWall, -kSlab}, {L, -W, kCeiling + kSlab}, wall_s));
  scene->add(make_box_between({-L, W, -kSlab}, {L, W + kWall, kCeiling + kSlab}, wall_n));
  scene->add(make_box_between({-L, -W, kCeiling}, {L, W, kCeiling + kSlab}, ceiling));
  scene->add(make_box_between({-L - kWall, -W - kWall, -kSlab}, {-L, W + kWall, kCeiling + kSlab}, end_wall));
  scene->add(make_box_between({L, -W - kWall, -kSlab}, {L + kWall, W + kWall, kCeiling + kSlab}, end_wall));

  Illumination& light = scene->illumination;
  light.sun_photons = 0.0;  // no windows: the lamps and the bounce light are all there is
  light.sky_photons = 0.0;
  light.bounce_photons = 6.0;
  light.seed = seed;
  const int lamps = static_cast<int>(std::floor((L - 1.0) / kLampPitch));
  for (int k = -lamps; k <= lamps; ++k) light.lamps.push_back({{k * kLampPitch, 0.0, kCeiling - 0.1}, kLampPhotonsAt1m});

  // Down the corridor and back, 0.2 m either side of the centre line; the walk starts at x = -30 m
  // heading +x, turns at x = 40 m and x = -40 m (160 m from the end walls).
  scene->paths.walk = {{-30.0, -0.2}, {40.0, -0.2}, {40.0, 0.2}, {-40.0, 0.2}, {-40.0, -0.2}};
  scene->paths.loop = scene->paths.walk;
  scene->paths.spin_center = {0.0, 0.0};
  scene->paths.spin_heading_rad = 0.0;
  scene->paths.corner_radius_m = 0.2;
  scene->build_acceleration(2.0);
  return scene;
}

}  // namespace lvo::sim
