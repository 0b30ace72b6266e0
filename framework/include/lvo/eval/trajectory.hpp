#pragma once
// Trajectories read from TUM or KITTI files (docs/METRICS.md "Inputs"). Both formats carry
// T_world_body: the pose of the body (here os_sensor) in a fixed world frame; KITTI rows have
// no timestamps.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace lvo::eval {

enum class TrajectoryFormat { Auto, Tum, Kitti };

/// "auto", "tum", "kitti".
const char* trajectory_format_name(TrajectoryFormat format);
/// Inverse of trajectory_format_name; throws ConfigError listing the choices.
TrajectoryFormat parse_trajectory_format(const std::string& word);

struct Trajectory {
  std::string path;                           ///< where it was read from (for messages)
  TrajectoryFormat format = TrajectoryFormat::Tum;
  std::vector<double> timestamps_s;           ///< one per pose (TUM); empty for KITTI
  std::vector<Eigen::Matrix4d> T_world_body;  ///< rigid, rotation re-orthonormalized on read

  bool has_timestamps() const { return !timestamps_s.empty(); }
  size_t size() const { return T_world_body.size(); }
};

/// Reads a TUM ("t tx ty tz qx qy qz qw", '#' comments) or KITTI (12 numbers, 3x4 row-major)
/// file. Auto picks the format from the column count of the first data row. Throws InputError
/// naming the file and line for unreadable files, wrong column counts, non-numbers, non-finite
/// values, non-unit quaternions, non-rotation matrices, non-increasing timestamps, no poses.
Trajectory read_trajectory(const std::string& path, TrajectoryFormat format = TrajectoryFormat::Auto);

/// The format of `path` by the column count of its first data row (8 = TUM, 12 = KITTI).
TrajectoryFormat detect_trajectory_format(const std::string& path);

}  // namespace lvo::eval
