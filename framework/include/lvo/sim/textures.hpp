#pragma once
// Procedural texture building blocks (deterministic by seed): smooth value noise, fractal noise,
// per-cell random values and the periodic patterns facades, pavements and floors are made of.
// Coordinates are metres on the surface.
//
// Every pattern is box-filtered over the pixel's footprint (`footprint`, in the same units as
// the coordinates): a real Ouster pixel integrates the light over its field of view, so detail
// finer than a pixel averages out instead of aliasing into patterns that stick to the pixel grid
// (which would bias any image tracker towards zero motion). footprint = 0 samples a point.
#include <cstdint>

#include <Eigen/Core>

namespace lvo::sim::texture {

/// Random value in [0, 1) attached to the integer lattice cell (i, j).
double cell_random(uint64_t seed, int64_t i, int64_t j);
/// Smooth (C1) value noise in [0, 1) with features of about 1 unit; fades to its mean 0.5 when
/// the footprint is larger than the features.
double value_noise(uint64_t seed, double x, double y, double footprint = 0.0);
/// Sum of `octaves` value noises at doubling frequencies, normalised to [0, 1); octaves finer
/// than the footprint contribute their mean.
double fbm(uint64_t seed, double x, double y, int octaves = 4, double footprint = 0.0);

/// How much of a pattern of period/feature size `size` survives a box filter of `footprint`:
/// 1 for features well above the footprint, 0 well below it.
double detail_weight(double size, double footprint);
/// Fraction of [u - footprint/2, u + footprint/2] inside [a, b] (the box-filtered indicator).
double interval_coverage(double u, double a, double b, double footprint);
/// Same for the periodic pulses [start + k * period, start + k * period + width].
double pulse_coverage(double u, double period, double start, double width, double footprint);
/// Lines of `width` centred on multiples of `period` (grout, seams, markings).
double line_coverage(double u, double period, double width, double footprint);

/// Running-bond brickwork at a point: how much of the footprint is mortar, and which brick.
struct BrickCell {
  double mortar = 0;  ///< 0..1
  int64_t row = 0, column = 0;
  double detail = 1;  ///< weight of per-brick variation that survives the footprint
};
BrickCell bricks(const Eigen::Vector2d& uv, double brick_w_m, double brick_h_m, double mortar_m, double footprint);

/// A rectangular grid of openings (windows, doors, panels) seen through the footprint.
struct OpeningCell {
  double glass = 0;  ///< coverage of the openings' insides, 0..1
  double frame = 0;  ///< coverage of their frame bands
  int64_t column = 0, row = 0;  ///< nearest opening
};
struct OpeningGrid {
  double u0_m = 0, v0_m = 0;        ///< lower-left corner of opening (0, 0)
  double pitch_u_m = 3, pitch_v_m = 3;
  double width_m = 1.4, height_m = 1.6;
  double frame_m = 0.08;
};
/// Openings start at v0 and repeat upwards only.
OpeningCell openings(const Eigen::Vector2d& uv, const OpeningGrid& grid, double footprint);

}  // namespace lvo::sim::texture
