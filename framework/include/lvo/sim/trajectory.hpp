#pragma once
// Sensor trajectories: the os_sensor pose as a smooth function of time, evaluated per column
// (every column of a scan is fired at its own time and pose, so scans are motion-distorted as
// real ones are).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include <Eigen/Geometry>

namespace lvo::sim {

class Scene;

enum class TrajectoryKind {
  Walk,   ///< handheld walking along the scene's route, 1.2-1.4 m/s, step bob and sway, turns
  Loop,   ///< handheld walk once around the scene's loop, ending where it started
  Crawl,  ///< slow vehicle/robot creeping along the route at 0.2 m/s with engine vibration
  Spin,   ///< handheld spin on the spot at 120 deg/s, the sensor at arm's length
};
const char* to_string(TrajectoryKind kind);
std::optional<TrajectoryKind> trajectory_kind_from_string(const std::string& name);
std::string trajectory_kind_names();  ///< "walk, loop, crawl, spin"

struct Trajectory {
  std::string name;
  /// A person carries the sensor: their body (behind and below it) is in the field of view.
  bool handheld = false;
  /// T_world_sensor(t): pose of the os_sensor frame in the scene, t in seconds from the first
  /// column of the first scan.
  std::function<Eigen::Isometry3d(double t_s)> T_world_sensor;
};

/// A trajectory of `kind` through `scene` lasting duration_s (the loop is timed to close
/// exactly then). Random phases and speed variations come from the seed.
Trajectory make_trajectory(TrajectoryKind kind, const Scene& scene, double duration_s, uint64_t seed);

/// The sensor never moves.
Trajectory static_trajectory(const Eigen::Isometry3d& T_world_sensor);
/// Constant linear velocity (world frame) and yaw rate from an initial pose.
Trajectory constant_velocity_trajectory(const Eigen::Isometry3d& T_world_sensor_0, const Eigen::Vector3d& velocity_world_mps,
                                        double yaw_rate_radps = 0.0);

/// Nominal speed of the walking trajectories and how long `lvo sim` needs for the loop to close
/// at it (for messages).
double nominal_walk_speed_mps();

}  // namespace lvo::sim
