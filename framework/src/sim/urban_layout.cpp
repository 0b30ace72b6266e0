#include "urban_layout.hpp"

#include <algorithm>
#include <cmath>

#include "lvo/sim/textures.hpp"

namespace lvo::sim::urban {

double ground_height(double x, double y) {
  // Which block footprint (lot + sidewalk) the point is on, if any.
  const double bx = std::round(x / kPitchX), by = std::round(y / kPitchY);
  if (std::abs(bx) > 1 || std::abs(by) > 1) return 0.0;
  const double lx = x - bx * kPitchX, ly = y - by * kPitchY;
  if (std::abs(lx) > kBlockHalfX || std::abs(ly) > kBlockHalfY) return 0.0;  // road
  const bool central = bx == 0 && by == 0;
  if (!central || std::abs(lx) > kLotHalfX || ly < -kLotHalfY || ly > kPlazaNorth) return kKerb;
  if (lx < kRampEast && ly < kRampNorth) return kKerb + (kPlazaTop - kKerb) * (lx - kRampWest) / (kRampEast - kRampWest);
  if (lx > kStairsWest && lx < kStairsEast && ly < kRampNorth) {
    const int step = std::clamp(static_cast<int>(std::floor((ly + kLotHalfY) / kStairsTread)), 0, kStairsSteps - 1);
    return kKerb + (kPlazaTop - kKerb) * (step + 1) / kStairsSteps;
  }
  return kPlazaTop;
}

namespace {

/// Markings of one road running along u (the across-road coordinate is w from the road's
/// centre line); `crossings` are the u of the roads meeting it. Coverage of a footprint f.
double paint_on_road(double u, double w, const double (&crossings)[2], double f) {
  using texture::interval_coverage;
  double d = 1e9, signed_d = 0;
  for (const double c : crossings)
    if (std::abs(u - c) < d) {
      d = std::abs(u - c);
      signed_d = u - c;
    }
  if (d < kRoadHalf) return 0.0;  // inside the intersection
  const double aw = std::abs(w);
  const double carriageway = interval_coverage(aw, -1.0, kRoadHalf - 0.15, f);  // not the gutter
  // Zebra crossing: stripes along the road, 0.5 m wide, 5.5..8.5 m from the crossing road's centre.
  const double zebra = interval_coverage(d, 5.5, 8.5, f) * texture::pulse_coverage(w, 1.0, 0.0, 0.5, f);
  // Stop line across the incoming lane (right-hand traffic).
  const double stop = signed_d * w > 0 ? interval_coverage(d, 8.8, 9.2, f) * interval_coverage(aw, -1.0, kRoadHalf - 0.3, f) : 0.0;
  const double lines = interval_coverage(d, 9.5, 1e9, f);
  const double centre = interval_coverage(w, -0.06, 0.06, f) * texture::pulse_coverage(u, 6.0, 0.0, 3.0, f);
  const double parking_line = interval_coverage(aw, 2.75, 2.85, f);
  const double bays = interval_coverage(d, 10.0, 1e9, f) * interval_coverage(aw, 2.8, 1e9, f) *
                      texture::line_coverage(u, 5.5, 0.1, f);
  return carriageway * std::min(1.0, zebra + stop + lines * (centre + parking_line) + bays);
}

}  // namespace

double road_paint(double x, double y, double footprint_m) {
  const double span_x = 1.5 * kPitchX - kRoadHalf, span_y = 1.5 * kPitchY - kRoadHalf;
  const double xs[2] = {-0.5 * kPitchX, 0.5 * kPitchX}, ys[2] = {-0.5 * kPitchY, 0.5 * kPitchY};
  for (const double yc : ys)
    if (std::abs(y - yc) < kRoadHalf && std::abs(x) < span_x) return paint_on_road(x, y - yc, xs, footprint_m);
  for (const double xc : xs)
    if (std::abs(x - xc) < kRoadHalf && std::abs(y) < span_y) return paint_on_road(y, xc - x, ys, footprint_m);
  return 0.0;
}

std::vector<Eigen::Vector2d> walk_route() {
  // Along the central block's south sidewalk, up the stairs, across the plaza, down the ramp,
  // round the block, over two roads and back: turns, kerbs, stairs and a ramp early on.
  const double stair_x = 0.5 * (kStairsWest + kStairsEast), ramp_y = 0.5 * (kRampSouth + kRampNorth);
  const double side_s = -kLotHalfY - 2.0, side_n = kLotHalfY + 2.0, side_w = -kLotHalfX - 2.0;
  const double north_block_s = kPitchY - kBlockHalfY + 2.0, east_block_w = kPitchX - kBlockHalfX + 2.0;
  return {{5, side_s},         {stair_x, side_s},      {stair_x, -10},      {-5, -7},
          {-8, ramp_y},        {side_w, ramp_y},       {side_w, side_n},    {0, side_n},
          {0, north_block_s},  {east_block_w, north_block_s}, {east_block_w, side_s}, {kLotHalfX + 2.0, side_s}};
}

std::vector<Eigen::Vector2d> loop_route() {
  const double x = kLotHalfX + 2.0, y = kLotHalfY + 2.0;
  return {{-x, -y}, {x, -y}, {x, y}, {-x, y}};
}

}  // namespace lvo::sim::urban
