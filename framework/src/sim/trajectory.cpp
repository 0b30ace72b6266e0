#include "lvo/sim/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "lvo/sim/random.hpp"
#include "lvo/sim/rounded_path.hpp"
#include "lvo/sim/scene.hpp"

namespace lvo::sim {

namespace {

constexpr double kWalkSpeed_mps = 1.3;
constexpr double kDeg = M_PI / 180.0;

Eigen::Isometry3d pose_from(const Eigen::Vector3d& p, double yaw, double pitch, double roll) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = p;
  return T;
}

/// Height of the ground under a walker along the path: the ground averaged over a stride with a
/// raised-cosine window 1 m wide, tabulated every centimetre of path and interpolated, so kerbs
/// and stairs are climbed over a step, the sensor's height is continuous in time and its
/// vertical velocity bounded (riser / tread times the walking speed on a staircase). An average of
/// a few point samples would not do: each sample crossing a stair edge moves the sensor by a
/// fraction of the riser in no time, centimetres that no within-sweep motion model describes.
class GroundProfile {
 public:
  GroundProfile(const Scene& scene, const RoundedPath& path, double s_end_m) {
    const int half = static_cast<int>(std::lround(0.5 * kWindow_m / kStep_m));
    const int n = static_cast<int>(std::ceil((s_end_m - kStart_m) / kStep_m)) + 2;
    std::vector<double> raw(static_cast<std::size_t>(n + 2 * half));
    for (int i = 0; i < n + 2 * half; ++i) {
      const Eigen::Vector2d p = path.position(kStart_m + (i - half) * kStep_m);
      raw[static_cast<std::size_t>(i)] = scene.ground_height_m(p.x(), p.y());
    }
    std::vector<double> w(static_cast<std::size_t>(2 * half + 1));
    double w_sum = 0;
    for (int k = -half; k <= half; ++k) w_sum += w[static_cast<std::size_t>(k + half)] = 0.5 * (1.0 + std::cos(M_PI * k / (half + 1)));
    z_.assign(static_cast<std::size_t>(n), 0.0);
    for (int i = 0; i < n; ++i) {
      double z = 0;
      for (int k = 0; k <= 2 * half; ++k) z += w[static_cast<std::size_t>(k)] * raw[static_cast<std::size_t>(i + k)];
      z_[static_cast<std::size_t>(i)] = z / w_sum;
    }
  }
  double at(double s_m) const {
    const double x = std::clamp((s_m - kStart_m) / kStep_m, 0.0, static_cast<double>(z_.size() - 1));
    const auto i = std::min(static_cast<std::size_t>(x), z_.size() - 2);
    const double f = x - static_cast<double>(i);
    return z_[i] + f * (z_[i + 1] - z_[i]);
  }

 private:
  static constexpr double kStep_m = 0.01, kWindow_m = 1.0, kStart_m = -1.0;
  std::vector<double> z_;
};

/// The periodic part of carrying a sensor while walking: vertical bob at the step frequency,
/// sway and yaw at half of it (left/right steps), slow drifts of the hands. All frequencies
/// can be snapped to whole cycles over a duration so that a loop ends exactly where it began.
struct GaitParameters {
  double step_hz = 1.9;
  double bob_m = 0.022, sway_m = 0.025;
  double yaw_rad = 2.0 * kDeg, pitch_rad = 1.2 * kDeg, roll_rad = 1.5 * kDeg;
  double drift_hz[3] = {0.11, 0.17, 0.23};
  double phase[8] = {};

  GaitParameters(uint64_t seed, double duration_s, bool whole_cycles) {
    KeyedRng rng(hash_keys({seed, 0x6A17}));
    step_hz = rng.uniform(1.75, 2.0);
    for (double& p : phase) p = rng.uniform(0.0, 2 * M_PI);
    for (double& f : drift_hz) f *= rng.uniform(0.8, 1.25);
    if (whole_cycles && duration_s > 0) {
      const auto snap = [duration_s](double hz, double multiple) {
        return std::max(multiple, std::round(hz * duration_s / multiple) * multiple) / duration_s;
      };
      step_hz = snap(step_hz, 2.0);  // even: the half-frequency sway closes too
      for (double& f : drift_hz) f = snap(f, 1.0);
    }
  }
  /// Offsets in the walker's frame: x forward, y left, z up; and attitude wobble.
  void at(double t, double& lateral, double& vertical, double& yaw, double& pitch, double& roll) const {
    const double w = 2 * M_PI * step_hz * t;
    const double d0 = 2 * M_PI * drift_hz[0] * t, d1 = 2 * M_PI * drift_hz[1] * t, d2 = 2 * M_PI * drift_hz[2] * t;
    lateral = sway_m * std::sin(0.5 * w + phase[0]) + 0.03 * std::sin(d0 + phase[5]);
    vertical = bob_m * std::sin(w + phase[1]) + 0.03 * std::sin(d1 + phase[6]);
    yaw = yaw_rad * std::sin(0.5 * w + phase[2]) + 2.5 * kDeg * std::sin(d2 + phase[7]);
    pitch = pitch_rad * std::sin(w + phase[3]) + 1.5 * kDeg * std::sin(d0 + phase[6]);
    roll = roll_rad * std::sin(0.5 * w + phase[4]) + 1.0 * kDeg * std::sin(d1 + phase[5]);
  }
};

/// Arc length travelled by time t for a speed profile, tabulated (a walker's speed varies).
class DistanceTable {
 public:
  DistanceTable(const std::function<double(double)>& speed_mps, double duration_s) {
    const int n = std::max(2, static_cast<int>(std::ceil(duration_s / kStep_s)) + 2);
    s_.resize(static_cast<std::size_t>(n));
    s_[0] = 0;
    for (int i = 1; i < n; ++i)
      s_[i] = s_[i - 1] + 0.5 * kStep_s * (speed_mps((i - 1) * kStep_s) + speed_mps(i * kStep_s));
  }
  double at(double t) const {
    const double x = std::max(0.0, t) / kStep_s;
    const auto i = std::min(static_cast<std::size_t>(x), s_.size() - 2);
    const double f = x - static_cast<double>(i);
    return s_[i] + f * (s_[i + 1] - s_[i]);  // beyond the table: extrapolates the last speed
  }

 private:
  static constexpr double kStep_s = 0.002;
  std::vector<double> s_;
};

Trajectory handheld_along(const Scene& scene, const std::vector<Eigen::Vector2d>& route, double duration_s,
                          uint64_t seed, bool loop) {
  auto path = std::make_shared<RoundedPath>(route, true, scene.paths.corner_radius_m);
  auto gait = std::make_shared<GaitParameters>(seed, duration_s, loop);
  KeyedRng rng(hash_keys({seed, 0x5EED}));
  const double speed_phase = rng.uniform(0.0, 2 * M_PI);
  const double hold_height_m = rng.uniform(1.45, 1.6);
  std::shared_ptr<DistanceTable> distance;
  if (loop) {
    // Exactly one lap in the duration, at constant mean speed: the end pose is the start pose.
    const double v = path->length_m() / std::max(duration_s, 1e-6);
    distance = std::make_shared<DistanceTable>([v](double) { return v; }, duration_s);
  } else {
    // Start from standing, then a walking pace that breathes a little.
    distance = std::make_shared<DistanceTable>(
        [speed_phase](double t) {
          const double ramp = t < 1.5 ? (t / 1.5) * (t / 1.5) * (3 - 2 * t / 1.5) : 1.0;
          return kWalkSpeed_mps * ramp * (1.0 + 0.07 * std::sin(2 * M_PI * t / 13.0 + speed_phase));
        },
        duration_s);
  }
  auto ground = std::make_shared<GroundProfile>(scene, *path, distance->at(duration_s) + 1.0);
  Trajectory traj;
  traj.name = loop ? "loop" : "walk";
  traj.handheld = true;
  traj.T_world_sensor = [=](double t) {
    const double s = distance->at(t);
    const Eigen::Vector2d p = path->position(s);
    const double heading = path->heading_rad(s);
    double lateral, vertical, yaw, pitch, roll;
    gait->at(t, lateral, vertical, yaw, pitch, roll);
    const Eigen::Vector2d left(-std::sin(heading), std::cos(heading));
    const Eigen::Vector2d xy = p + lateral * left;
    const double z = ground->at(s) + hold_height_m + vertical;
    return pose_from({xy.x(), xy.y(), z}, heading + yaw, pitch, roll);
  };
  return traj;
}

Trajectory crawl_along(const Scene& scene, double duration_s, uint64_t seed) {
  auto path = std::make_shared<RoundedPath>(scene.paths.walk, true, scene.paths.corner_radius_m);
  KeyedRng rng(hash_keys({seed, 0xC4A3}));
  const double phase = rng.uniform(0.0, 2 * M_PI);
  const double v = 0.2;
  auto distance = std::make_shared<DistanceTable>(
      [v](double t) { return v * (t < 2.0 ? t / 2.0 : 1.0); }, duration_s);
  auto ground = std::make_shared<GroundProfile>(scene, *path, distance->at(duration_s) + 1.0);
  Trajectory traj;
  traj.name = "crawl";
  traj.T_world_sensor = [=](double t) {
    const double s = distance->at(t);
    const Eigen::Vector2d p = path->position(s);
    const double heading = path->heading_rad(s);
    // Engine/track vibration: small, fast; the mount rocks a little with the ground.
    const double pitch = 0.25 * kDeg * std::sin(2 * M_PI * 6.3 * t + phase) + 0.4 * kDeg * std::sin(2 * M_PI * 0.3 * t);
    const double roll = 0.2 * kDeg * std::sin(2 * M_PI * 4.1 * t + 2 * phase);
    const double z = ground->at(s) + 1.0 + 0.004 * std::sin(2 * M_PI * 6.3 * t);
    return pose_from({p.x(), p.y(), z}, heading, pitch, roll);
  };
  return traj;
}

Trajectory spin_in_place(const Scene& scene, double duration_s, uint64_t seed) {
  auto gait = std::make_shared<GaitParameters>(seed, duration_s, false);
  const Eigen::Vector2d c = scene.paths.spin_center;
  const double h0 = scene.paths.spin_heading_rad;
  const double ground = scene.ground_height_m(c.x(), c.y());
  const double rate = 120.0 * kDeg, ramp_s = 0.6, arm_m = 0.3;
  Trajectory traj;
  traj.name = "spin";
  traj.handheld = true;
  traj.T_world_sensor = [=](double t) {
    // Yaw rate ramps up smoothly, then the operator keeps turning; the sensor, held at arm's
    // length, moves on a circle around them.
    const double yaw = h0 + (t < ramp_s ? rate * t * t / (2 * ramp_s) : rate * (t - 0.5 * ramp_s));
    double lateral, vertical, dyaw, pitch, roll;
    gait->at(t, lateral, vertical, dyaw, pitch, roll);
    const Eigen::Vector2d xy = c + arm_m * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
    return pose_from({xy.x(), xy.y(), ground + 1.45 + 0.5 * vertical}, yaw + 0.5 * dyaw, pitch, roll);
  };
  return traj;
}

}  // namespace

const char* to_string(TrajectoryKind kind) {
  switch (kind) {
    case TrajectoryKind::Walk: return "walk";
    case TrajectoryKind::Loop: return "loop";
    case TrajectoryKind::Crawl: return "crawl";
    case TrajectoryKind::Spin: return "spin";
  }
  return "?";
}

std::optional<TrajectoryKind> trajectory_kind_from_string(const std::string& name) {
  for (const auto k : {TrajectoryKind::Walk, TrajectoryKind::Loop, TrajectoryKind::Crawl, TrajectoryKind::Spin})
    if (name == to_string(k)) return k;
  return std::nullopt;
}

std::string trajectory_kind_names() { return "walk, loop, crawl, spin"; }

double nominal_walk_speed_mps() { return kWalkSpeed_mps; }

Trajectory make_trajectory(TrajectoryKind kind, const Scene& scene, double duration_s, uint64_t seed) {
  switch (kind) {
    case TrajectoryKind::Walk: return handheld_along(scene, scene.paths.walk, duration_s, seed, false);
    case TrajectoryKind::Loop: return handheld_along(scene, scene.paths.loop, duration_s, seed, true);
    case TrajectoryKind::Crawl: return crawl_along(scene, duration_s, seed);
    case TrajectoryKind::Spin: return spin_in_place(scene, duration_s, seed);
  }
  return static_trajectory(Eigen::Isometry3d::Identity());
}

Trajectory static_trajectory(const Eigen::Isometry3d& T_world_sensor) {
  Trajectory t;
  t.name = "static";
  t.T_world_sensor = [T_world_sensor](double) { return T_world_sensor; };
  return t;
}

Trajectory constant_velocity_trajectory(const Eigen::Isometry3d& T0, const Eigen::Vector3d& v, double yaw_rate) {
  Trajectory t;
  t.name = "constant-velocity";
  t.T_world_sensor = [T0, v, yaw_rate](double time_s) {
    Eigen::Isometry3d T = T0;
    T.translation() += v * time_s;
    T.linear() = Eigen::AngleAxisd(yaw_rate * time_s, Eigen::Vector3d::UnitZ()).toRotationMatrix() * T0.linear();
    return T;
  };
  return t;
}

}  // namespace lvo::sim
