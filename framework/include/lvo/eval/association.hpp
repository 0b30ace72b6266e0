#pragma once
// Pairs ground-truth and estimated poses (docs/METRICS.md "Association"), as evo's
// sync.associate_trajectories does by timestamp, or by index as the KITTI devkit does.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "lvo/eval/trajectory.hpp"

namespace lvo::eval {

enum class AssociationMode {
  Auto,       ///< by timestamp when both files have stamps (TUM), else by index
  Timestamp,  ///< nearest stamp within max_time_diff_s
  Index       ///< pose i with pose i; the trajectories must have the same length
};

struct AssociationOptions {
  AssociationMode mode = AssociationMode::Auto;
  double max_time_diff_s = 0.01;  ///< evo's t_max_diff default
  double time_offset_s = 0.0;     ///< added to the estimate's stamps before matching (evo's t_offset)
  /// By timestamp: the GT pose AT each estimate's stamp, interpolated between the two GT poses
  /// around it (position linear, rotation slerp) when they are at most max_gt_gap_s apart,
  /// instead of the nearest GT pose (for a GT at other times than the estimate, e.g. 100 Hz
  /// motion capture, or stamped at the scans' column 0 while lvo run stamps its pose times).
  bool interpolate_gt = false;
  double max_gt_gap_s = 0.2;
};

/// Pose pairs i = 0..n-1 in time order: Q_i = T_world_gt[i] (reference), P_i = T_world_est[i].
struct AssociatedPoses {
  AssociationMode mode = AssociationMode::Index;  ///< the mode actually used (never Auto)
  std::vector<double> time_s;   ///< the estimate's stamp (+ offset); the index when by index
  std::vector<Eigen::Matrix4d> T_world_gt;
  std::vector<Eigen::Matrix4d> T_world_est;
  std::vector<size_t> gt_index;   ///< row of each pair in the GT file's pose list
  std::vector<size_t> est_index;  ///< row of each pair in the estimate's pose list
  size_t gt_total = 0;            ///< poses in the GT file
  size_t est_total = 0;           ///< poses in the estimate file
  double max_abs_time_diff_s = 0; ///< largest |t_gt - t_est| among the kept pairs (0 by index; to the nearer GT pose when interpolated)
  bool gt_interpolated = false;   ///< the GT poses were interpolated at the estimate's stamps

  size_t size() const { return T_world_gt.size(); }
};

/// Throws InputError when fewer than 2 pairs result (no metric is defined then), when a
/// timestamp association is asked for a file without stamps, or when an index association
/// gets trajectories of different lengths (the message names both files and counts).
AssociatedPoses associate(const Trajectory& gt, const Trajectory& est, const AssociationOptions& options);

}  // namespace lvo::eval
