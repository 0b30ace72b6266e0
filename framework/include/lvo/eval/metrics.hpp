#pragma once
// The accuracy metrics, exactly as defined in docs/METRICS.md. Poses come in pairs:
// Q_i = T_world_gt[i] (reference), P_i = T_world_est[i] (estimate), same length, time order.
#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace lvo::eval {

using Poses = std::vector<Eigen::Matrix4d>;

/// evo's statistics of an error sequence. Every field is NaN when count == 0.
/// std is the population standard deviation (divide by n, as numpy.std).
struct ErrorStats {
  size_t count = 0;
  double rmse = 0, mean = 0, median = 0, std = 0, min = 0, max = 0;
};
ErrorStats compute_error_stats(const std::vector<double>& values);

/// Mean and population standard deviation of one signed component.
struct AxisStats {
  double mean = 0;
  double std = 0;
};

/// The six components of a relative pose error: x, y, z [m] of its translation, then roll,
/// pitch, yaw [deg] of its rotation.
inline constexpr std::array<const char*, 6> kAxisNames = {"x", "y", "z", "roll", "pitch", "yaw"};
inline constexpr std::array<const char*, 6> kAxisUnits = {"m", "m", "m", "deg", "deg", "deg"};

/// Roll, pitch, yaw [deg] with R = Rz(yaw) * Ry(pitch) * Rx(roll) (Z-Y-X, intrinsic; aerospace /
/// ROS tf convention); pitch in [-90, 90], roll and yaw in (-180, 180].
Eigen::Vector3d roll_pitch_yaw_deg(const Eigen::Matrix3d& R);
/// Geodesic angle |log(R)| [deg], acos((tr R - 1) / 2) with the argument clamped to [-1, 1].
double rotation_angle_deg(const Eigen::Matrix3d& R);
/// (A^-1 B) for rigid 4x4 transforms, computed with the transpose (no general inverse).
Eigen::Matrix4d relative_pose(const Eigen::Matrix4d& A, const Eigen::Matrix4d& B);

/// Per-step error (the seed's Table 4.1): for each consecutive pair (i, i+1),
/// E_i = (Q_i^-1 Q_{i+1})^-1 (P_i^-1 P_{i+1}), expressed in the GT body frame at i+1.
struct StepErrors {
  std::vector<double> time_s;                     ///< time of pose i+1
  std::vector<std::array<double, 6>> components;  ///< x,y,z [m] of t(E_i), roll,pitch,yaw [deg] of R(E_i)
  std::vector<double> translation_m;              ///< |t(E_i)|
  std::vector<double> rotation_deg;               ///< rotation_angle_deg(R(E_i))
  std::array<AxisStats, 6> axis;                  ///< over all steps, per component
  double t_rmse_m = 0;                            ///< sqrt(mean |t(E_i)|^2)
  double r_rmse_deg = 0;                          ///< sqrt(mean angle(E_i)^2)
  size_t count() const { return translation_m.size(); }
};
StepErrors compute_step_errors(const Poses& T_world_gt, const Poses& T_world_est, const std::vector<double>& time_s);

/// The KITTI devkit's segment lengths (100..800 m) and the seed's handheld ones (10..80 m).
std::vector<double> kitti_segment_lengths_m();
std::vector<double> handheld_segment_lengths_m();

/// dist[k] = sum_{j<k} |t(Q_{j+1}) - t(Q_j)| (the devkit's trajectoryDistances).
std::vector<double> cumulative_path_length_m(const Poses& T_world);

/// One devkit segment: first..last frame, nominal length L, E = (P_f^-1 P_l)^-1 (Q_f^-1 Q_l).
struct DriftEntry {
  size_t first = 0, last = 0;
  double length_m = 0;
  double t_err = 0;          ///< |t(E)| / L, a fraction
  double r_err_rad_per_m = 0;///< angle(R(E)) / L
};
struct DriftLength {
  double length_m = 0;
  size_t count = 0;          ///< segments of this length; 0 -> the means are NaN
  double t_pct = 0;          ///< 100 * mean t_err over this length's segments
  double r_deg_per_m = 0;    ///< mean r_err in deg/m
};
struct Drift {
  size_t step_frames = 10;
  double gt_path_length_m = 0;
  std::vector<DriftEntry> entries;        ///< in devkit order (first frame, then length)
  std::vector<DriftLength> per_length;    ///< one per requested length, in the order given
  size_t count = 0;
  double t_pct = 0;          ///< pooled mean over every (segment, length) entry, as the devkit; NaN if none
  double r_deg_per_m = 0;
};
/// The KITTI devkit's evaluate_odometry procedure (calcSequenceErrors) on GT path lengths.
Drift compute_drift(const Poses& T_world_gt, const Poses& T_world_est, const std::vector<double>& lengths_m,
                    size_t step_frames = 10);

/// Absolute pose error after alignment (evo APE): E_i = P_i^-1 Q_i; translation ||t_P - t_Q||.
struct Ape {
  std::vector<double> translation_m;
  std::vector<double> rotation_deg;
  ErrorStats t;   ///< t.rmse = ATE
  ErrorStats r;
};
Ape compute_ape(const Poses& T_world_gt, const Poses& T_world_est_aligned);

enum class DeltaUnit { Frames, Meters };
struct RpeOptions {
  double delta = 1.0;
  DeltaUnit unit = DeltaUnit::Frames;
  bool all_pairs = false;
  double delta_tolerance = 0.1;  ///< meters + all_pairs: accept |L_ij - delta| <= tol * delta (evo)
};
/// "f" or "m"; throws ConfigError otherwise.
DeltaUnit parse_delta_unit(const std::string& word);

/// evo RPE: E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j); pairs from the estimate's indices / path.
struct Rpe {
  RpeOptions options;
  std::vector<std::pair<size_t, size_t>> pairs;
  std::vector<double> translation_m;
  std::vector<double> rotation_deg;
  ErrorStats t, r;
};
/// The (i, j) pairs evo's filter_pairs_by_index / filter_pairs_by_path picks on `T_world`.
std::vector<std::pair<size_t, size_t>> rpe_pairs(const Poses& T_world, const RpeOptions& options);
Rpe compute_rpe(const Poses& T_world_gt, const Poses& T_world_est, const RpeOptions& options);

}  // namespace lvo::eval
