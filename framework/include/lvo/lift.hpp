#pragma once
// Lifting 2D matches to 3D-3D correspondences through the organized scans they came from.
//
// Pixel coordinates follow lvo_correspondence_2d: continuous, (0.5, 0.5) is the centre of the
// pixel in row 0, column 0; u is the COLUMN, v the ROW (note: LidarScan's own "(u, v)" index
// notation is row-first). The image pixel grid is the scan's H x W destaggered grid. u wraps
// modulo W (a 360-degree scan: columns 0 and W-1 are neighbours); v outside [0, H) is rejected.
//
// Per pixel:
//  1. The nearest pixel (floor(u), floor(v)) must be valid and not at a depth discontinuity
//     with any valid 4-neighbour: such a pixel may be a mixed return between foreground and
//     background (an invalid neighbour, i.e. no return, is not a discontinuity). This gate
//     applies to the sub-pixel path too, so that every point within half a pixel of an edge
//     pixel is rejected whichever side of the object it is on.
//  2. subpixel: bilinear interpolation of xyz (and range) over the 2x2 pixel centres around
//     (u, v) when all four are valid and their ranges are continuous, (max - min) / min <=
//     max_depth_jump_fraction. In the top and bottom half-rows the row index is clamped, so the
//     interpolation is along u only. Otherwise (or with subpixel off) the nearest pixel's xyz.
//  3. The range of the result must be in [min_range_m, max_range_m].
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "lvo/lidar_scan.hpp"
#include "lvo/sdk/abi.h"

namespace lvo {

struct LiftOptions {
  double min_range_m = 0.5;    ///< closer returns are rejected (sensor housing, the vehicle)
  double max_range_m = 200.0;  ///< farther returns are rejected
  /// Neighbouring ranges r_a, r_b are continuous if |r_a - r_b| <= fraction * min(r_a, r_b).
  /// 0.1 cuts object silhouettes but keeps flat ground 1.8 m below the sensor out to ~15 m
  /// with 64 beams (0.7 deg apart: adjacent beams differ by ~7% at 10 m, ~14% at 20 m) and to
  /// ~30 m with 128 beams; raise it to keep grazing ground farther out.
  double max_depth_jump_fraction = 0.1;
  bool subpixel = true;  ///< false: always the nearest pixel
  /// Correspondence weight = inverse relative variance of the pair, assuming per-point noise
  /// sigma^2 ~ sigma_range^2 + (range * sigma_angle)^2 and reference = sigma_range / sigma_angle:
  ///   weight = 2 / ((1 + (r_prev / ref)^2) + (1 + (r_cur / ref)^2)),  1 at short range.
  /// <= 0: every weight is 1.
  double weight_reference_range_m = 20.0;
};

/// Counts of one lift_correspondences call: input = lifted + the rejections. A rejected match
/// is counted once, under the first failing end (prev is checked before cur).
struct LiftStats {
  std::size_t input = 0;
  std::size_t lifted = 0;
  std::size_t outside_image = 0;  ///< v outside [0, H) or non-finite coordinates
  std::size_t invalid = 0;        ///< no valid return at the pixel(s)
  std::size_t discontinuity = 0;  ///< mixed pixel at a depth edge
  std::size_t out_of_range = 0;   ///< range outside [min_range_m, max_range_m]
};

enum class LiftOutcome { lifted, outside_image, invalid, discontinuity, out_of_range };

struct LiftedPixel {
  LiftOutcome outcome = LiftOutcome::invalid;
  Eigen::Vector3d xyz_m = Eigen::Vector3d::Zero();  ///< sensor frame (valid if lifted)
  double range_m = 0.0;                             ///< range channel at the point
  bool interpolated = false;                        ///< bilinear (true) or nearest pixel
};

/// One pixel with the reason of a rejection. Throws std::invalid_argument if the scan's
/// range_m / xyz_m / valid sizes do not match H x W.
LiftedPixel lift_pixel_detailed(const LidarScan& scan, float u, float v, const LiftOptions& options);

/// One pixel; nullopt when rejected.
std::optional<Eigen::Vector3d> lift_pixel(const LidarScan& scan, float u, float v, const LiftOptions& options);

/// The weight rule documented at LiftOptions::weight_reference_range_m.
double lift_weight(double range_prev_m, double range_cur_m, const LiftOptions& options);

/// Lifts `count` matches (prev pixel in `prev`, cur pixel in `cur`) into `out`, which is
/// cleared first; its capacity is reused (no allocation once it has held `count`). `stats`,
/// if given, is overwritten; `source_index`, if given, gets the index of the match each output
/// came from (e.g. to look up its pixel's firing time).
void lift_correspondences(const LidarScan& prev, const LidarScan& cur, const lvo_correspondence_2d* matches,
                          std::size_t count, const LiftOptions& options, std::vector<lvo_correspondence_3d>& out,
                          LiftStats* stats = nullptr, std::vector<uint32_t>* source_index = nullptr);

}  // namespace lvo
