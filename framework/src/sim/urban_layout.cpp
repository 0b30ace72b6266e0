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
/// centre line); `crossings` are the u of the roads meeting it.
bool paint_on_road(double u, double w, const double (&crossings)[2]) {
  double d = 1e9, signed_d = 0;
  for (const double c : crossings)
    if (std::abs(u - c) < d) {
      d = std::abs(u - c);
      signed_d = u - c;
    }
  if (d < kRoadHalf) return false;  // inside the intersection
  const double aw = std::abs(w);
  if (aw > kRoadHalf - 0.15) return false;  // gutter
  if (d > 5.5 && d < 8.5) return std::fmod(w + 100.0, 1.0) < 0.5;  // zebra crossing
  if (d > 8.8 && d < 9.2) return signed_d * w > 0 && aw < kRoadHalf - 0.3;  // stop line on the incoming lane
  if (d > 9.5 && aw < 0.06) return std::fmod(u + 1000.0, 6.0) < 3.0;  // centre dashes
  if (d > 9.5 && std::abs(aw - 2.8) < 0.05) return true;            // parking lane line
  if (d > 10.0 && aw > 2.8 && texture::on_grid_line(u, 5.5, 0.1)) return true;  // parking bays
  return false;
}

}  // namespace

bool road_paint(double x, double y) {
  const double span_x = 1.5 * kPitchX - kRoadHalf, span_y = 1.5 * kPitchY - kRoadHalf;
  const double xs[2] = {-0.5 * kPitchX, 0.5 * kPitchX}, ys[2] = {-0.5 * kPitchY, 0.5 * kPitchY};
  for (const double yc : ys)
    if (std::abs(y - yc) < kRoadHalf && std::abs(x) < span_x) return paint_on_road(x, y - yc, xs);
  for (const double xc : xs)
    if (std::abs(x - xc) < kRoadHalf && std::abs(y) < span_y) return paint_on_road(y, xc - x, ys);
  return false;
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

double distance_to_route(const std::vector<Eigen::Vector2d>& route, const Eigen::Vector2d& p) {
  double best = 1e300;
  for (std::size_t i = 0; i < route.size(); ++i) {
    const Eigen::Vector2d a = route[i], b = route[(i + 1) % route.size()];
    const Eigen::Vector2d ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
    best = std::min(best, (a + t * ab - p).norm());
  }
  return best;
}

}  // namespace lvo::sim::urban
