#include "lvo/sim/textures.hpp"

#include <algorithm>
#include <cmath>

#include "lvo/sim/random.hpp"

namespace lvo::sim::texture {

double cell_random(uint64_t seed, int64_t i, int64_t j) {
  return unit_from_hash(hash_keys({seed, static_cast<uint64_t>(i), static_cast<uint64_t>(j)}));
}

double detail_weight(double size, double footprint) {
  if (footprint <= 0) return 1.0;
  // Full detail above two footprints, none below half of one (a box filter's first zero).
  return std::clamp((size / footprint - 0.5) / 1.5, 0.0, 1.0);
}

double value_noise(uint64_t seed, double x, double y, double footprint) {
  const double w = detail_weight(1.0, footprint);
  if (w <= 0) return 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const auto i = static_cast<int64_t>(fx), j = static_cast<int64_t>(fy);
  const double tx = x - fx, ty = y - fy;
  const double sx = tx * tx * (3 - 2 * tx), sy = ty * ty * (3 - 2 * ty);  // smoothstep: no lattice creases
  const double a = cell_random(seed, i, j), b = cell_random(seed, i + 1, j);
  const double c = cell_random(seed, i, j + 1), d = cell_random(seed, i + 1, j + 1);
  const double v = (a + (b - a) * sx) * (1 - sy) + (c + (d - c) * sx) * sy;
  return 0.5 + w * (v - 0.5);
}

double fbm(uint64_t seed, double x, double y, int octaves, double footprint) {
  double sum = 0, weight = 1, total = 0, f = 1;
  for (int o = 0; o < octaves; ++o) {
    sum += weight * value_noise(seed + static_cast<uint64_t>(o) * 7919u, x * f, y * f, footprint * f);
    total += weight;
    weight *= 0.5;
    f *= 2.03;  // not exactly 2: octaves do not line up
  }
  return sum / total;
}

double interval_coverage(double u, double a, double b, double footprint) {
  if (footprint <= 1e-9) return u >= a && u <= b ? 1.0 : 0.0;
  const double lo = std::max(a, u - 0.5 * footprint), hi = std::min(b, u + 0.5 * footprint);
  return std::max(0.0, hi - lo) / footprint;
}

namespace {
/// Length of [start + k P, start + k P + width] (all k) below x: the pulse train's integral.
double pulse_integral(double x, double period, double start, double width) {
  const double t = x - start;
  const double k = std::floor(t / period);
  return k * width + std::clamp(t - k * period, 0.0, width);
}
}  // namespace

double pulse_coverage(double u, double period, double start, double width, double footprint) {
  if (footprint <= 1e-9) {
    const double t = u - start - period * std::floor((u - start) / period);
    return t <= width ? 1.0 : 0.0;
  }
  return (pulse_integral(u + 0.5 * footprint, period, start, width) -
          pulse_integral(u - 0.5 * footprint, period, start, width)) /
         footprint;
}

double line_coverage(double u, double period, double width, double footprint) {
  return pulse_coverage(u, period, -0.5 * width, width, footprint);
}

BrickCell bricks(const Eigen::Vector2d& uv, double brick_w_m, double brick_h_m, double mortar_m, double footprint) {
  BrickCell c;
  c.row = static_cast<int64_t>(std::floor(uv.y() / brick_h_m));
  const double shift = (c.row & 1) ? 0.5 * brick_w_m : 0.0;  // running bond
  const double shifted = uv.x() + shift;
  c.column = static_cast<int64_t>(std::floor(shifted / brick_w_m));
  // Bed joints along u and head joints along v, combined as independent coverages.
  const double bed = pulse_coverage(uv.y(), brick_h_m, 0.0, mortar_m, footprint);
  const double head = pulse_coverage(shifted, brick_w_m, 0.0, mortar_m, footprint);
  c.mortar = 1.0 - (1.0 - bed) * (1.0 - head);
  c.detail = detail_weight(brick_h_m, footprint);
  return c;
}

OpeningCell openings(const Eigen::Vector2d& uv, const OpeningGrid& g, double footprint) {
  OpeningCell c;
  const double u = uv.x() - g.u0_m, v = uv.y() - g.v0_m;
  c.column = static_cast<int64_t>(std::floor((u + 0.5 * (g.pitch_u_m - g.width_m)) / g.pitch_u_m));
  c.row = static_cast<int64_t>(std::floor((v + 0.5 * (g.pitch_v_m - g.height_m)) / g.pitch_v_m));
  const double f = g.frame_m;
  // Separable box filter of a rectangle grid: coverage along u times coverage along v.
  const double outer_u = pulse_coverage(u, g.pitch_u_m, 0.0, g.width_m, footprint);
  const double inner_u = pulse_coverage(u, g.pitch_u_m, f, g.width_m - 2 * f, footprint);
  const double below = interval_coverage(v, -1e9, 0.0, footprint);  // no openings below v0
  const double outer_v = pulse_coverage(v, g.pitch_v_m, 0.0, g.height_m, footprint) * (1.0 - below);
  const double inner_v = pulse_coverage(v, g.pitch_v_m, f, g.height_m - 2 * f, footprint) * (1.0 - below);
  c.glass = inner_u * inner_v;
  c.frame = std::max(0.0, outer_u * outer_v - c.glass);
  return c;
}

}  // namespace lvo::sim::texture
