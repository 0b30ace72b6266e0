#pragma once
// A route through a scene: a polyline whose corners are replaced by circular arcs (a walker or
// vehicle turns along a curve, not on the spot), parameterised by arc length.
#include <vector>

#include <Eigen/Core>

namespace lvo::sim {

/// Distance from p to the nearest segment of a polyline (closed: the last point connects to
/// the first). Scene builders keep their objects off the routes with it.
double distance_to_polyline(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& p, bool closed = true);

class RoundedPath {
 public:
  /// At least two distinct waypoints. closed: the last waypoint connects back to the first.
  /// corner_radius_m is reduced where segments are too short for it. Throws std::invalid_argument.
  RoundedPath(const std::vector<Eigen::Vector2d>& waypoints, bool closed, double corner_radius_m);

  double length_m() const { return length_m_; }
  bool closed() const { return closed_; }
  /// Position at arc length s (closed: s wraps around; open: clamped to the ends).
  Eigen::Vector2d position(double s_m) const;
  /// Direction of travel at s, radians, continuous along the path (closed paths add the total
  /// turn of 2*pi*k per lap, so it never jumps).
  double heading_rad(double s_m) const;

 private:
  struct Piece {
    bool arc = false;
    double s0 = 0, length = 0;
    Eigen::Vector2d start = Eigen::Vector2d::Zero(), dir = Eigen::Vector2d::UnitX();  // lines
    Eigen::Vector2d center = Eigen::Vector2d::Zero();                                 // arcs
    double radius = 0, angle0 = 0, sweep = 0;
    double heading0 = 0;  ///< unwrapped heading at the piece's start
  };
  const Piece& piece_at(double& s_m, int& lap) const;
  void add_line(const Eigen::Vector2d& a, const Eigen::Vector2d& b);

  std::vector<Piece> pieces_;
  double length_m_ = 0;
  double total_turn_rad_ = 0;
  bool closed_ = false;
};

}  // namespace lvo::sim
