#include "lvo/sim/textures.hpp"

#include <cmath>

#include "lvo/sim/random.hpp"

namespace lvo::sim::texture {

double cell_random(uint64_t seed, int64_t i, int64_t j) {
  return unit_from_hash(hash_keys({seed, static_cast<uint64_t>(i), static_cast<uint64_t>(j)}));
}

double value_noise(uint64_t seed, double x, double y) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto i = static_cast<int64_t>(fx), j = static_cast<int64_t>(fy);
  const double tx = x - fx, ty = y - fy;
  const double sx = tx * tx * (3 - 2 * tx), sy = ty * ty * (3 - 2 * ty);  // smoothstep: no lattice creases
  const double a = cell_random(seed, i, j), b = cell_random(seed, i + 1, j);
  const double c = cell_random(seed, i, j + 1), d = cell_random(seed, i + 1, j + 1);
  return (a + (b - a) * sx) * (1 - sy) + (c + (d - c) * sx) * sy;
}

double fbm(uint64_t seed, double x, double y, int octaves) {
  double sum = 0, weight = 1, total = 0, f = 1;
  for (int o = 0; o < octaves; ++o) {
    sum += weight * value_noise(seed + static_cast<uint64_t>(o) * 7919u, x * f, y * f);
    total += weight;
    weight *= 0.5;
    f *= 2.03;  // not exactly 2: octaves do not line up
  }
  return sum / total;
}

bool on_grid_line(double u, double period, double width) {
  const double r = u - period * std::floor(u / period);
  return r < 0.5 * width || r > period - 0.5 * width;
}

BrickCell bricks(const Eigen::Vector2d& uv, double brick_w_m, double brick_h_m, double mortar_m) {
  BrickCell c;
  c.row = static_cast<int64_t>(std::floor(uv.y() / brick_h_m));
  const double shifted = uv.x() + ((c.row & 1) ? 0.5 * brick_w_m : 0.0);  // running bond
  c.column = static_cast<int64_t>(std::floor(shifted / brick_w_m));
  const double ru = shifted - c.column * brick_w_m, rv = uv.y() - c.row * brick_h_m;
  c.mortar = ru < mortar_m || rv < mortar_m;
  return c;
}

OpeningCell openings(const Eigen::Vector2d& uv, const OpeningGrid& g) {
  OpeningCell c;
  const double u = uv.x() - g.u0_m, v = uv.y() - g.v0_m;
  if (v < 0) return c;
  c.column = static_cast<int64_t>(std::floor(u / g.pitch_u_m));
  c.row = static_cast<int64_t>(std::floor(v / g.pitch_v_m));
  if (c.row >= g.rows) return c;
  c.u_in = u - c.column * g.pitch_u_m;
  c.v_in = v - c.row * g.pitch_v_m;
  const double f = g.frame_m;
  if (c.u_in > g.width_m || c.v_in > g.height_m) return c;  // wall between openings
  if (c.u_in < f || c.u_in > g.width_m - f || c.v_in < f || c.v_in > g.height_m - f) {
    c.frame = true;  // the frame band around the glass (the sill at the bottom)
    return c;
  }
  c.inside = true;
  return c;
}

}  // namespace lvo::sim::texture
