// Relative drift over distance intervals: the KITTI devkit's evaluate_odometry.cpp
// (calcSequenceErrors), with the segment lengths as a parameter (docs/METRICS.md "Drift").
#include <cmath>
#include <limits>

#include "lvo/errors.hpp"
#include "lvo/eval/metrics.hpp"

namespace lvo::eval {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

/// The devkit's lastFrameFromSegmentLength: first k >= first with dist[k] > dist[first] + L.
long last_frame_from_segment_length(const std::vector<double>& dist_m, size_t first, double length_m) {
  for (size_t k = first; k < dist_m.size(); ++k)
    if (dist_m[k] > dist_m[first] + length_m) return static_cast<long>(k);
  return -1;
}

DriftLength average_length(const std::vector<DriftEntry>& entries, double length_m) {
  DriftLength out;
  out.length_m = length_m;
  double t_sum = 0, r_sum = 0;
  for (const DriftEntry& e : entries) {
    if (e.length_m != length_m) continue;
    ++out.count;
    t_sum += e.t_err;
    r_sum += e.r_err_rad_per_m;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.t_pct = out.count ? 100.0 * t_sum / static_cast<double>(out.count) : nan;
  out.r_deg_per_m = out.count ? kRadToDeg * r_sum / static_cast<double>(out.count) : nan;
  return out;
}

}  // namespace

std::vector<double> kitti_segment_lengths_m() { return {100, 200, 300, 400, 500, 600, 700, 800}; }
std::vector<double> handheld_segment_lengths_m() { return {10, 20, 30, 40, 50, 60, 70, 80}; }

std::vector<double> cumulative_path_length_m(const Poses& T_world) {
  std::vector<double> dist_m;
  dist_m.reserve(T_world.size());
  double total_m = 0;
  for (size_t k = 0; k < T_world.size(); ++k) {
    if (k > 0) total_m += (T_world[k].topRightCorner<3, 1>() - T_world[k - 1].topRightCorner<3, 1>()).norm();
    dist_m.push_back(total_m);
  }
  return dist_m;
}

Drift compute_drift(const Poses& T_world_gt, const Poses& T_world_est, const std::vector<double>& lengths_m,
                    size_t step_frames) {
  if (T_world_gt.size() != T_world_est.size()) throw InputError("drift: GT and estimate must have the same length");
  if (step_frames == 0) throw ConfigError("drift: the first-frame step must be at least 1 frame");
  for (double L : lengths_m)
    if (!(L > 0)) throw ConfigError("drift: segment lengths must be positive, got " + std::to_string(L));
  Drift d;
  d.step_frames = step_frames;
  const std::vector<double> dist_m = cumulative_path_length_m(T_world_gt);
  d.gt_path_length_m = dist_m.empty() ? 0.0 : dist_m.back();
  for (size_t first = 0; first < T_world_gt.size(); first += step_frames) {
    for (double L : lengths_m) {
      const long last = last_frame_from_segment_length(dist_m, first, L);
      if (last < 0) continue;
      const size_t l = static_cast<size_t>(last);
      const Eigen::Matrix4d dQ = relative_pose(T_world_gt[first], T_world_gt[l]);
      const Eigen::Matrix4d dP = relative_pose(T_world_est[first], T_world_est[l]);
      const Eigen::Matrix4d E = relative_pose(dP, dQ);  // devkit: inverse(pose_delta_result) * pose_delta_gt
      const double angle_rad = rotation_angle_deg(E.topLeftCorner<3, 3>()) / kRadToDeg;
      d.entries.push_back(DriftEntry{first, l, L, E.topRightCorner<3, 1>().norm() / L, angle_rad / L});
    }
  }
  double t_sum = 0, r_sum = 0;
  for (const DriftEntry& e : d.entries) {
    t_sum += e.t_err;
    r_sum += e.r_err_rad_per_m;
  }
  d.count = d.entries.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  d.t_pct = d.count ? 100.0 * t_sum / static_cast<double>(d.count) : nan;
  d.r_deg_per_m = d.count ? kRadToDeg * r_sum / static_cast<double>(d.count) : nan;
  for (double L : lengths_m) d.per_length.push_back(average_length(d.entries, L));
  return d;
}

}  // namespace lvo::eval
