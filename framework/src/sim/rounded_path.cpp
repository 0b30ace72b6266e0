#include "lvo/sim/rounded_path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lvo::sim {

using Eigen::Vector2d;

namespace {
double cross2(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }
Vector2d left_of(const Vector2d& d) { return {-d.y(), d.x()}; }
}  // namespace

void RoundedPath::add_line(const Vector2d& a, const Vector2d& b) {
  const double len = (b - a).norm();
  if (len < 1e-9) return;
  Piece p;
  p.s0 = length_m_;
  p.length = len;
  p.start = a;
  p.dir = (b - a) / len;
  pieces_.push_back(p);
  length_m_ += len;
}

double distance_to_polyline(const std::vector<Vector2d>& points, const Vector2d& p, bool closed) {
  double best = 1e300;
  const std::size_t n = points.size();
  for (std::size_t i = 0; i + (closed ? 0 : 1) < n; ++i) {
    const Vector2d a = points[i], b = points[(i + 1) % n];
    const Vector2d ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
    best = std::min(best, (a + t * ab - p).norm());
  }
  return n == 1 ? (points[0] - p).norm() : best;
}

RoundedPath::RoundedPath(const std::vector<Vector2d>& input, bool closed, double corner_radius_m) : closed_(closed) {
  std::vector<Vector2d> w;
  for (const Vector2d& p : input)
    if (w.empty() || (p - w.back()).norm() > 1e-6) w.push_back(p);
  if (closed && w.size() > 1 && (w.front() - w.back()).norm() < 1e-6) w.pop_back();
  if (w.size() < 2) throw std::invalid_argument("RoundedPath needs two distinct waypoints");
  const int n = static_cast<int>(w.size());
  const auto at = [&](int i) { return w[static_cast<std::size_t>((i % n + n) % n)]; };

  // Corner i: tangent points on its two segments and the arc between them.
  struct Corner {
    Vector2d in_point, out_point, center;
    double radius = 0, angle0 = 0, sweep = 0;
  };
  std::vector<Corner> corners(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    Corner& c = corners[static_cast<std::size_t>(i)];
    c.in_point = c.out_point = at(i);
    if (!closed && (i == 0 || i == n - 1)) continue;
    const Vector2d a = (at(i) - at(i - 1)).normalized(), b = (at(i + 1) - at(i)).normalized();
    const double turn = std::atan2(cross2(a, b), a.dot(b));
    if (std::abs(turn) < 1e-6 || std::abs(turn) > M_PI - 1e-3) continue;
    const double room = 0.45 * std::min((at(i) - at(i - 1)).norm(), (at(i + 1) - at(i)).norm());
    const double tan_half = std::tan(0.5 * std::abs(turn));
    const double tangent = std::min(corner_radius_m * tan_half, room);
    c.radius = tangent / tan_half;
    c.in_point = at(i) - a * tangent;
    c.out_point = at(i) + b * tangent;
    c.center = c.in_point + left_of(a) * (turn > 0 ? c.radius : -c.radius);
    const Vector2d r0 = c.in_point - c.center;
    c.angle0 = std::atan2(r0.y(), r0.x());
    c.sweep = turn;
  }
  const int segments = closed ? n : n - 1;
  for (int i = 0; i < segments; ++i) {
    const Corner& from = corners[static_cast<std::size_t>(i)];
    const Corner& to = corners[static_cast<std::size_t>((i + 1) % n)];
    add_line(from.out_point, to.in_point);
    if (to.radius > 0 && (closed || i + 1 < n - 1)) {
      Piece p;
      p.arc = true;
      p.s0 = length_m_;
      p.center = to.center;
      p.radius = to.radius;
      p.angle0 = to.angle0;
      p.sweep = to.sweep;
      p.length = to.radius * std::abs(to.sweep);
      pieces_.push_back(p);
      length_m_ += p.length;
    }
  }
  if (pieces_.empty()) throw std::invalid_argument("RoundedPath has zero length");
  // Unwrapped headings: each piece starts where the previous one ended.
  double heading = 0;
  for (std::size_t k = 0; k < pieces_.size(); ++k) {
    Piece& p = pieces_[k];
    if (!p.arc) {
      const double h = std::atan2(p.dir.y(), p.dir.x());
      heading = k == 0 ? h : heading + std::remainder(h - heading, 2 * M_PI);
    }
    p.heading0 = heading;
    if (p.arc) heading += p.sweep;
  }
  // A lap of a closed path turns by a whole number of revolutions (corner 0's arc ends it).
  const double start = pieces_.front().heading0;
  total_turn_rad_ = closed ? std::round((heading - start) / (2 * M_PI)) * 2 * M_PI : 0.0;
}

const RoundedPath::Piece& RoundedPath::piece_at(double& s, int& lap) const {
  lap = 0;
  if (closed_) {
    lap = static_cast<int>(std::floor(s / length_m_));
    s -= lap * length_m_;
  } else {
    s = std::clamp(s, 0.0, length_m_);
  }
  const auto it = std::upper_bound(pieces_.begin(), pieces_.end(), s, [](double v, const Piece& p) { return v < p.s0; });
  const Piece& p = it == pieces_.begin() ? pieces_.front() : *(it - 1);
  s = std::clamp(s - p.s0, 0.0, p.length);
  return p;
}

Vector2d RoundedPath::position(double s_m) const {
  int lap = 0;
  const Piece& p = piece_at(s_m, lap);
  if (!p.arc) return p.start + p.dir * s_m;
  const double a = p.angle0 + (p.sweep > 0 ? 1 : -1) * s_m / p.radius;
  return p.center + p.radius * Vector2d(std::cos(a), std::sin(a));
}

double RoundedPath::heading_rad(double s_m) const {
  int lap = 0;
  const Piece& p = piece_at(s_m, lap);
  const double h = p.arc ? p.heading0 + (p.sweep > 0 ? 1 : -1) * s_m / p.radius : p.heading0;
  return h + lap * total_turn_rad_;
}

}  // namespace lvo::sim
