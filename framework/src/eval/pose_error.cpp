// Absolute and relative pose errors as evo defines them (docs/METRICS.md "ATE", "RPE").
#include <cmath>

#include "lvo/errors.hpp"
#include "lvo/eval/metrics.hpp"

namespace lvo::eval {

DeltaUnit parse_delta_unit(const std::string& word) {
  if (word == "f") return DeltaUnit::Frames;
  if (word == "m") return DeltaUnit::Meters;
  throw ConfigError("unknown RPE delta unit '" + word + "' (f = frames, m = meters)");
}

Ape compute_ape(const Poses& T_world_gt, const Poses& T_world_est_aligned) {
  if (T_world_gt.size() != T_world_est_aligned.size()) throw InputError("APE: GT and estimate must have the same length");
  Ape a;
  for (size_t i = 0; i < T_world_gt.size(); ++i) {
    const Eigen::Matrix4d E = relative_pose(T_world_est_aligned[i], T_world_gt[i]);  // P_i^-1 Q_i
    a.translation_m.push_back((T_world_est_aligned[i].topRightCorner<3, 1>() - T_world_gt[i].topRightCorner<3, 1>()).norm());
    a.rotation_deg.push_back(rotation_angle_deg(E.topLeftCorner<3, 3>()));
  }
  a.t = compute_error_stats(a.translation_m);
  a.r = compute_error_stats(a.rotation_deg);
  return a;
}

std::vector<std::pair<size_t, size_t>> rpe_pairs(const Poses& T_world, const RpeOptions& o) {
  if (!(o.delta > 0)) throw ConfigError("RPE: delta must be positive");
  std::vector<std::pair<size_t, size_t>> pairs;
  const size_t n = T_world.size();
  if (o.unit == DeltaUnit::Frames) {
    const size_t delta = static_cast<size_t>(std::llround(o.delta));
    if (delta == 0 || std::abs(o.delta - static_cast<double>(delta)) > 1e-9)
      throw ConfigError("RPE: a delta in frames must be a whole number >= 1");
    if (o.all_pairs) {
      for (size_t i = 0; i + delta < n; ++i) pairs.emplace_back(i, i + delta);
    } else {
      for (size_t i = 0; i + delta < n; i += delta) pairs.emplace_back(i, i + delta);
    }
    return pairs;
  }
  const std::vector<double> dist_m = cumulative_path_length_m(T_world);
  if (o.all_pairs) {
    // evo filter_pairs_by_path(all_pairs): for each i the j > i whose path length is closest to delta.
    for (size_t i = 0; i + 1 < n; ++i) {
      size_t best = i + 1;
      for (size_t j = i + 1; j < n; ++j)
        if (std::abs(dist_m[j] - dist_m[i] - o.delta) < std::abs(dist_m[best] - dist_m[i] - o.delta)) best = j;
      if (std::abs(dist_m[best] - dist_m[i] - o.delta) <= o.delta_tolerance * o.delta) pairs.emplace_back(i, best);
    }
    return pairs;
  }
  // evo filter_pairs_by_path: an anchor each time the accumulated length reaches delta; pose 0 is
  // not an anchor, pairs are consecutive anchors.
  std::vector<size_t> anchors;
  double accumulated_m = 0;
  for (size_t i = 1; i < n; ++i) {
    accumulated_m += dist_m[i] - dist_m[i - 1];
    if (accumulated_m >= o.delta) {
      anchors.push_back(i);
      accumulated_m = 0;
    }
  }
  for (size_t k = 0; k + 1 < anchors.size(); ++k) pairs.emplace_back(anchors[k], anchors[k + 1]);
  return pairs;
}

Rpe compute_rpe(const Poses& T_world_gt, const Poses& T_world_est, const RpeOptions& options) {
  if (T_world_gt.size() != T_world_est.size()) throw InputError("RPE: GT and estimate must have the same length");
  Rpe r;
  r.options = options;
  r.pairs = rpe_pairs(T_world_est, options);
  for (const auto& [i, j] : r.pairs) {
    const Eigen::Matrix4d E =
        relative_pose(relative_pose(T_world_gt[i], T_world_gt[j]), relative_pose(T_world_est[i], T_world_est[j]));
    r.translation_m.push_back(E.topRightCorner<3, 1>().norm());
    r.rotation_deg.push_back(rotation_angle_deg(E.topLeftCorner<3, 3>()));
  }
  r.t = compute_error_stats(r.translation_m);
  r.r = compute_error_stats(r.rotation_deg);
  return r;
}

}  // namespace lvo::eval
