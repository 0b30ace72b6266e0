#pragma once
// Aligning the estimate to the ground truth before absolute errors (docs/METRICS.md "Alignment"):
// Umeyama (1991) least squares on positions, as evo's -a (SE(3)) and -as (Sim(3)).
#include <string>
#include <vector>

#include <Eigen/Core>

namespace lvo::eval {

enum class AlignMode {
  None,    ///< use the estimate as it is (its world = the first scan's frame)
  Origin,  ///< T such that the first estimated pose equals the first GT pose (evo --align_origin)
  SE3,     ///< Umeyama rotation + translation
  Sim3     ///< Umeyama rotation + translation + scale
};

/// "none", "origin", "se3", "sim3".
const char* align_mode_name(AlignMode mode);
/// Inverse of align_mode_name; throws ConfigError listing the choices.
AlignMode parse_align_mode(const std::string& word);

/// x_gt = scale * R_gt_est * x_est + t_gt_est for a position of the estimate.
struct Alignment {
  AlignMode mode = AlignMode::None;
  Eigen::Matrix3d R_gt_est = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_gt_est_m = Eigen::Vector3d::Zero();
  double scale = 1.0;
  size_t num_poses_used = 0;
  /// The estimate's positions are (nearly) collinear, so Umeyama cannot fix the rotation about
  /// that line: the rotation came from the orientations instead (see align_trajectory).
  bool degenerate_positions = false;
};

/// Umeyama on the positions dst_i ~ c R src_i + t (each 3 x N). With with_scale false, c = 1.
/// Throws InputError for fewer than 2 points.
Alignment umeyama_alignment(const Eigen::Matrix3Xd& src_m, const Eigen::Matrix3Xd& dst_m, bool with_scale);

/// The alignment of T_world_est onto T_world_gt (same length). n_to_align > 0 uses only the
/// first n pairs (evo --n_to_align). For SE3/Sim3 with (nearly) collinear estimated positions
/// (second principal variance < kCollinearVarianceRatio of the first, e.g. a short straight
/// run), position-only Umeyama leaves the rotation about the line to noise; then R is the
/// chordal mean of R(Q_i) R(P_i)^T, the scale (Sim3) the ratio of the position spreads and
/// t = mu_gt - c R mu_est, and degenerate_positions is set.
Alignment align_trajectory(const std::vector<Eigen::Matrix4d>& T_world_gt, const std::vector<Eigen::Matrix4d>& T_world_est,
                           AlignMode mode, size_t n_to_align = 0);

inline constexpr double kCollinearVarianceRatio = 2.5e-3;  ///< lateral spread < 5 % of the extent

/// Each pose mapped into the GT world: R' = R_gt_est R, t' = scale R_gt_est t + t_gt_est.
std::vector<Eigen::Matrix4d> apply_alignment(const Alignment& alignment, const std::vector<Eigen::Matrix4d>& T_world_est);

}  // namespace lvo::eval
