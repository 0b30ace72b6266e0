#pragma once
// Acceleration structure of the simulator: a uniform 2D grid over x-y (the scenes are 2.5D:
// streets, corridors, terrain) whose cells list the primitives overlapping them and the z range
// they occupy. A ray walks the cells it crosses in order (2D DDA) and skips cells whose z range
// it passes above or below, so a beam stops at the first wall it meets.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "lvo/sim/primitives.hpp"

namespace lvo::sim {

class UniformGrid {
 public:
  /// Indexes `primitives` (by position in the vector) in cells of cell_m x cell_m.
  void build(const std::vector<Primitive>& primitives, double cell_m);

  /// Calls visit(cell_primitives, t_exit) for every cell the ray crosses between t = 0 and t_max,
  /// nearest first, skipping cells whose z range the ray misses. t_exit is where the ray leaves
  /// the cell; visit returns true to stop (it found a hit before t_exit).
  template <class Visit>
  void walk(const Ray& ray, double t_max, Visit&& visit) const;

  const Aabb& bounds() const { return bounds_; }
  int cells_x() const { return nx_; }
  int cells_y() const { return ny_; }

 private:
  struct Cell {
    uint32_t first = 0, count = 0;
    float z_min = 0, z_max = 0;
  };
  Aabb bounds_;
  double cell_m_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<Cell> cells_;
  std::vector<uint32_t> items_;
};

template <class Visit>
void UniformGrid::walk(const Ray& ray, double t_max, Visit&& visit) const {
  if (cells_.empty()) return;
  const double ox = ray.origin.x(), oy = ray.origin.y(), oz = ray.origin.z();
  const double dx = ray.dir.x(), dy = ray.dir.y(), dz = ray.dir.z();
  // Clip the ray to the grid's x-y rectangle and z slab.
  double t0 = 0.0, t1 = t_max;
  const double o[3] = {ox, oy, oz}, d[3] = {dx, dy, dz};
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (o[k] < bounds_.min[k] || o[k] > bounds_.max[k]) return;
      continue;
    }
    double ta = (bounds_.min[k] - o[k]) / d[k], tb = (bounds_.max[k] - o[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return;
  const double inv_cell = 1.0 / cell_m_;
  const double sx = (ox + t0 * dx - bounds_.min.x()) * inv_cell, sy = (oy + t0 * dy - bounds_.min.y()) * inv_cell;
  int ix = std::clamp(static_cast<int>(std::floor(sx)), 0, nx_ - 1);
  int iy = std::clamp(static_cast<int>(std::floor(sy)), 0, ny_ - 1);
  const int step_x = dx > 0 ? 1 : -1, step_y = dy > 0 ? 1 : -1;
  const double big = 1e300;
  const double delta_x = std::abs(dx) > 1e-15 ? cell_m_ / std::abs(dx) : big;
  const double delta_y = std::abs(dy) > 1e-15 ? cell_m_ / std::abs(dy) : big;
  double next_x = std::abs(dx) > 1e-15
                      ? ((bounds_.min.x() + (ix + (dx > 0 ? 1 : 0)) * cell_m_) - ox) / dx
                      : big;
  double next_y = std::abs(dy) > 1e-15
                      ? ((bounds_.min.y() + (iy + (dy > 0 ? 1 : 0)) * cell_m_) - oy) / dy
                      : big;
  double t_enter = t0;
  while (t_enter <= t1) {
    const double t_exit = std::min({next_x, next_y, t1});
    const Cell& cell = cells_[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(ix)];
    if (cell.count > 0) {
      const double za = oz + t_enter * dz, zb = oz + t_exit * dz;
      if (std::max(za, zb) >= cell.z_min && std::min(za, zb) <= cell.z_max &&
          visit(std::span<const uint32_t>(items_.data() + cell.first, cell.count), t_exit))
        return;
    }
    if (t_exit >= t1) return;
    if (next_x < next_y) {
      ix += step_x;
      if (ix < 0 || ix >= nx_) return;
      t_enter = next_x;
      next_x += delta_x;
    } else {
      iy += step_y;
      if (iy < 0 || iy >= ny_) return;
      t_enter = next_y;
      next_y += delta_y;
    }
  }
}

}  // namespace lvo::sim
