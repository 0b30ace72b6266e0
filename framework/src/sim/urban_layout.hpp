#pragma once
// Dimensions of the urban scene (metres): a 3 x 3 grid of city blocks around the origin, each
// a raised sidewalk ring around a building lot, with 10 m roads between them. The central
// block's south half is a plaza 1.2 m up, reached by a ramp (west) and stairs (east).
#include <vector>

#include <Eigen/Core>

namespace lvo::sim::urban {

constexpr double kLotHalfX = 22.0, kLotHalfY = 15.0;      // building lot of a block
constexpr double kBlockHalfX = 26.0, kBlockHalfY = 19.0;  // lot + 4 m sidewalk
constexpr double kRoadHalf = 5.0;
constexpr double kPitchX = 2 * kBlockHalfX + 2 * kRoadHalf, kPitchY = 2 * kBlockHalfY + 2 * kRoadHalf;
constexpr double kKerb = 0.15;      // sidewalk height above the road
constexpr double kPlazaTop = 1.2;   // plaza level
constexpr double kPlazaNorth = 0.0;  // plaza spans y in [-kLotHalfY, kPlazaNorth] of the central lot
constexpr double kRampWest = -22.0, kRampEast = -9.4, kRampSouth = -15.0, kRampNorth = -12.5;
constexpr double kStairsWest = 14.0, kStairsEast = 20.0, kStairsTread = 0.3;
constexpr int kStairsSteps = 7;
constexpr double kWorldHalf = 200.0;  // ground extent

/// Centre of block (i, j), i, j in -1..1.
inline Eigen::Vector2d block_center(int i, int j) { return {i * kPitchX, j * kPitchY}; }

/// Walkable height at (x, y): road 0, sidewalks kKerb, the plaza, ramp and stairs.
double ground_height(double x, double y);
/// How much of a footprint at (x, y) is white road paint (centre dashes, parking lines, zebra
/// crossings, stop lines), 0..1.
double road_paint(double x, double y, double footprint_m);
/// The routes of the scene (closed polylines).
std::vector<Eigen::Vector2d> walk_route();
std::vector<Eigen::Vector2d> loop_route();

}  // namespace lvo::sim::urban
