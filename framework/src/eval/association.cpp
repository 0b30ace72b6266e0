#include "lvo/eval/association.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "lvo/errors.hpp"

namespace lvo::eval {

namespace {

std::string seconds(double t_s) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.3f", t_s);
  return buf;
}

/// Index of the stamp in the sorted `stamps` nearest to t.
size_t nearest_stamp(const std::vector<double>& stamps, double t) {
  const auto it = std::lower_bound(stamps.begin(), stamps.end(), t);
  if (it == stamps.begin()) return 0;
  if (it == stamps.end()) return stamps.size() - 1;
  const size_t hi = static_cast<size_t>(it - stamps.begin());
  return (t - stamps[hi - 1]) <= (stamps[hi] - t) ? hi - 1 : hi;
}

void push_pair(AssociatedPoses& out, const Trajectory& gt, size_t g, const Trajectory& est, size_t e, double t_s) {
  out.time_s.push_back(t_s);
  out.T_world_gt.push_back(gt.T_world_body[g]);
  out.T_world_est.push_back(est.T_world_body[e]);
  out.gt_index.push_back(g);
  out.est_index.push_back(e);
}

/// evo: iterate the stamps of the trajectory with fewer poses, take the nearest stamp of the
/// other, keep it if |dt| <= max. A pose of the longer one may be used twice (as in evo).
void associate_by_timestamp(const Trajectory& gt, const Trajectory& est, const AssociationOptions& o, AssociatedPoses& out) {
  std::vector<double> est_stamps_s = est.timestamps_s;
  for (double& t : est_stamps_s) t += o.time_offset_s;
  const bool iterate_gt = gt.size() <= est.size();
  const std::vector<double>& outer = iterate_gt ? gt.timestamps_s : est_stamps_s;
  const std::vector<double>& inner = iterate_gt ? est_stamps_s : gt.timestamps_s;
  for (size_t i = 0; i < outer.size(); ++i) {
    const size_t j = nearest_stamp(inner, outer[i]);
    const double dt_s = std::abs(outer[i] - inner[j]);
    if (dt_s > o.max_time_diff_s) continue;
    const size_t g = iterate_gt ? i : j, e = iterate_gt ? j : i;
    push_pair(out, gt, g, est, e, est_stamps_s[e]);
    out.max_abs_time_diff_s = std::max(out.max_abs_time_diff_s, dt_s);
  }
  if (out.size() < 2)
    throw InputError("associated only " + std::to_string(out.size()) + " pose pair(s) within " +
                     std::to_string(o.max_time_diff_s) + " s: GT " + gt.path + " spans " + seconds(gt.timestamps_s.front()) +
                     ".." + seconds(gt.timestamps_s.back()) + " s, estimate " + est.path + " spans " +
                     seconds(est_stamps_s.front()) + ".." + seconds(est_stamps_s.back()) +
                     " s (with offset); check that both use the same clock, or set --t-offset / --t-max-diff (lvo run "
                     "stamps each pose at its scan's pose time, column 0 + 0.2113 of the sweep: for a GT stamped at "
                     "the scan times run with runner.pose_time_fraction: 0)");
}

/// The GT pose at each estimate stamp (+ offset), interpolated between the GT poses around it.
void associate_interpolating(const Trajectory& gt, const Trajectory& est, const AssociationOptions& o, AssociatedPoses& out) {
  out.gt_interpolated = true;
  const std::vector<double>& stamps = gt.timestamps_s;
  for (size_t e = 0; e < est.size(); ++e) {
    const double t = est.timestamps_s[e] + o.time_offset_s;
    const auto it = std::lower_bound(stamps.begin(), stamps.end(), t);
    if (it == stamps.end()) continue;  // after the GT
    const size_t hi = static_cast<size_t>(it - stamps.begin());
    size_t lo = hi;
    if (stamps[hi] > t) {
      if (hi == 0) continue;  // before the GT
      lo = hi - 1;
    }
    const double gap_s = stamps[hi] - stamps[lo];
    if (gap_s > o.max_gt_gap_s) continue;
    const double alpha = gap_s > 0.0 ? (t - stamps[lo]) / gap_s : 0.0;
    const Eigen::Matrix4d& A = gt.T_world_body[lo];
    const Eigen::Matrix4d& B = gt.T_world_body[hi];
    const Eigen::Quaterniond qa(Eigen::Matrix3d(A.topLeftCorner<3, 3>())), qb(Eigen::Matrix3d(B.topLeftCorner<3, 3>()));
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() = qa.slerp(alpha, qb).toRotationMatrix();
    T.topRightCorner<3, 1>() = (1.0 - alpha) * A.topRightCorner<3, 1>() + alpha * B.topRightCorner<3, 1>();
    const size_t nearer = alpha <= 0.5 ? lo : hi;
    out.time_s.push_back(t);
    out.T_world_gt.push_back(T);
    out.T_world_est.push_back(est.T_world_body[e]);
    out.gt_index.push_back(nearer);
    out.est_index.push_back(e);
    out.max_abs_time_diff_s = std::max(out.max_abs_time_diff_s, std::abs(stamps[nearer] - t));
  }
  if (out.size() < 2)
    throw InputError("interpolated the GT at only " + std::to_string(out.size()) + " estimate stamp(s): GT " + gt.path +
                     " spans " + seconds(stamps.front()) + ".." + seconds(stamps.back()) + " s, estimate " + est.path +
                     " spans " + seconds(est.timestamps_s.front() + o.time_offset_s) + ".." +
                     seconds(est.timestamps_s.back() + o.time_offset_s) +
                     " s (with offset), GT poses at most " + seconds(o.max_gt_gap_s) +
                     " s apart around each (--t-max-gap); check that both use the same clock");
}

void associate_by_index(const Trajectory& gt, const Trajectory& est, AssociatedPoses& out) {
  if (gt.size() != est.size())
    throw InputError("by-index association needs trajectories of the same length: GT " + gt.path + " has " +
                     std::to_string(gt.size()) + " poses, estimate " + est.path + " has " + std::to_string(est.size()) + " poses" +
                     (gt.has_timestamps() && est.has_timestamps()
                          ? ""
                          : " (KITTI-format files have no timestamps, so they can only be associated by index)"));
  for (size_t i = 0; i < gt.size(); ++i) push_pair(out, gt, i, est, i, static_cast<double>(i));
  if (out.size() < 2) throw InputError("need at least 2 poses to evaluate, " + gt.path + " has " + std::to_string(gt.size()));
}

}  // namespace

AssociatedPoses associate(const Trajectory& gt, const Trajectory& est, const AssociationOptions& options) {
  AssociatedPoses out;
  out.gt_total = gt.size();
  out.est_total = est.size();
  const bool both_stamped = gt.has_timestamps() && est.has_timestamps();
  out.mode = options.mode == AssociationMode::Auto ? (both_stamped ? AssociationMode::Timestamp : AssociationMode::Index)
                                                   : options.mode;
  if (out.mode == AssociationMode::Timestamp) {
    for (const Trajectory* t : {&gt, &est})
      if (!t->has_timestamps())
        throw InputError(t->path + ": has no timestamps (KITTI format), so it cannot be associated by timestamp; "
                         "associate by index instead (--by-index)");
    if (options.interpolate_gt)
      associate_interpolating(gt, est, options, out);
    else
      associate_by_timestamp(gt, est, options, out);
  } else {
    associate_by_index(gt, est, out);
  }
  return out;
}

}  // namespace lvo::eval
