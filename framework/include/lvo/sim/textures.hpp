#pragma once
// Procedural texture building blocks (deterministic by seed): smooth value noise, fractal noise,
// per-cell random values and the periodic patterns facades, pavements and floors are made of.
// Coordinates are metres on the surface.
#include <cstdint>

#include <Eigen/Core>

namespace lvo::sim::texture {

/// Random value in [0, 1) attached to the integer lattice cell (i, j).
double cell_random(uint64_t seed, int64_t i, int64_t j);
/// Smooth (C1) value noise in [0, 1) with features of about 1 unit.
double value_noise(uint64_t seed, double x, double y);
/// Sum of `octaves` value noises at doubling frequencies, normalised to [0, 1).
double fbm(uint64_t seed, double x, double y, int octaves = 4);

/// Periodic band: true within width/2 of a multiple of period (grout lines, seams, markings).
bool on_grid_line(double u, double period, double width);

/// Running-bond brickwork: which brick a point is on, or whether it is on the mortar.
struct BrickCell {
  bool mortar = false;
  int64_t row = 0, column = 0;
};
BrickCell bricks(const Eigen::Vector2d& uv, double brick_w_m, double brick_h_m, double mortar_m);

/// A rectangular grid of openings (windows, doors, panels): which one a point is in.
struct OpeningCell {
  bool inside = false;   ///< in an opening
  bool frame = false;    ///< on the opening's frame band
  int64_t column = 0, row = 0;
  double u_in = 0, v_in = 0;  ///< position inside the opening from its lower-left corner, metres
};
struct OpeningGrid {
  double u0_m = 0, v0_m = 0;        ///< lower-left corner of opening (0, 0)
  double pitch_u_m = 3, pitch_v_m = 3;
  double width_m = 1.4, height_m = 1.6;
  double frame_m = 0.08;
  int64_t rows = 1 << 20;           ///< openings above v0 (floors)
};
OpeningCell openings(const Eigen::Vector2d& uv, const OpeningGrid& grid);

}  // namespace lvo::sim::texture
