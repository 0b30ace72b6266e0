#pragma once
// Hand-made trajectories with known metric values, and writers for TUM/KITTI test files.
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lvo/eval/trajectory.hpp"

namespace lvo::test {

inline constexpr double kPi = 3.14159265358979323846;
inline double deg2rad(double d) { return d * kPi / 180.0; }

inline Eigen::Matrix4d translation(double x, double y, double z) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topRightCorner<3, 1>() = Eigen::Vector3d(x, y, z);
  return T;
}

inline Eigen::Matrix4d rotation_z(double yaw_rad) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

inline Eigen::Matrix4d pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = t;
  return T;
}

/// n poses along x, step_m apart, no rotation.
inline std::vector<Eigen::Matrix4d> straight_line(size_t n, double step_m) {
  std::vector<Eigen::Matrix4d> poses;
  for (size_t i = 0; i < n; ++i) poses.push_back(translation(static_cast<double>(i) * step_m, 0, 0));
  return poses;
}

/// Composes relative motions: T_0 = I, T_{i+1} = T_i * steps[i].
inline std::vector<Eigen::Matrix4d> integrate(const std::vector<Eigen::Matrix4d>& steps) {
  std::vector<Eigen::Matrix4d> poses{Eigen::Matrix4d::Identity()};
  for (const Eigen::Matrix4d& s : steps) poses.push_back(poses.back() * s);
  return poses;
}

inline eval::Trajectory make_trajectory(const std::vector<Eigen::Matrix4d>& poses, double t0_s = 0.0, double dt_s = 0.1,
                                        const std::string& name = "memory") {
  eval::Trajectory t;
  t.path = name;
  t.format = eval::TrajectoryFormat::Tum;
  t.T_world_body = poses;
  for (size_t i = 0; i < poses.size(); ++i) t.timestamps_s.push_back(t0_s + dt_s * static_cast<double>(i));
  return t;
}

inline void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

inline std::string tum_text(const std::vector<Eigen::Matrix4d>& poses, double t0_s = 0.0, double dt_s = 0.1) {
  std::string text = "# timestamp tx ty tz qx qy qz qw\n";
  char buf[256];
  for (size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Quaterniond q(Eigen::Matrix3d(poses[i].topLeftCorner<3, 3>()));
    std::snprintf(buf, sizeof(buf), "%.9f %.9f %.9f %.9f %.12f %.12f %.12f %.12f\n", t0_s + dt_s * static_cast<double>(i),
                  poses[i](0, 3), poses[i](1, 3), poses[i](2, 3), q.x(), q.y(), q.z(), q.w());
    text += buf;
  }
  return text;
}

inline std::string kitti_text(const std::vector<Eigen::Matrix4d>& poses) {
  std::string text;
  char buf[64];
  for (const Eigen::Matrix4d& T : poses) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) {
        std::snprintf(buf, sizeof(buf), "%s%.12e", (r || c) ? " " : "", T(r, c));
        text += buf;
      }
    text += "\n";
  }
  return text;
}

}  // namespace lvo::test
