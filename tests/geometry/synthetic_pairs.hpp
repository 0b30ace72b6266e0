#pragma once
// Synthetic correspondences with a known motion, for the geometry tests.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lvo/geometry/rigid_motion.hpp"

namespace lvo::test {

/// A random rotation (uniform axis, angle up to max_angle_rad) and translation (each axis
/// uniform in [-max_translation_m, max_translation_m]).
inline geometry::RigidMotion random_motion(std::mt19937_64& rng, double max_angle_rad, double max_translation_m) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
  geometry::RigidMotion m;
  m.R_prev_cur = Eigen::AngleAxisd(max_angle_rad * std::abs(unit(rng)), axis).toRotationMatrix();
  m.t_prev_cur = max_translation_m * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
  return m;
}

/// Owns points and exposes them as PointPairs.
struct PairSet {
  std::vector<Eigen::Vector3d> p_prev_m;
  std::vector<Eigen::Vector3d> p_cur_m;
  std::vector<double> weight;
  std::vector<bool> is_outlier;

  geometry::PointPairs view() const { return {p_prev_m, p_cur_m, weight}; }
  std::size_t size() const { return p_cur_m.size(); }

  void add(const Eigen::Vector3d& prev, const Eigen::Vector3d& cur, double w = 1.0, bool outlier = false) {
    p_prev_m.push_back(prev);
    p_cur_m.push_back(cur);
    weight.push_back(w);
    is_outlier.push_back(outlier);
  }
};

/// Points of a LiDAR-like scene in the current frame: uniform in a box around the sensor
/// (|x|, |y| <= half_extent_m, z in [-2, 4] m), at least 1 m from the origin.
inline Eigen::Vector3d random_scene_point(std::mt19937_64& rng, double half_extent_m = 30.0) {
  std::uniform_real_distribution<double> xy(-half_extent_m, half_extent_m);
  std::uniform_real_distribution<double> z(-2.0, 4.0);
  for (;;) {
    const Eigen::Vector3d p(xy(rng), xy(rng), z(rng));
    if (p.norm() >= 1.0) return p;
  }
}

/// n pairs p_prev = T p_cur + noise (isotropic Gaussian, sigma noise_m per axis), of which
/// round(outlier_fraction * n) have p_prev replaced by an unrelated scene point.
inline PairSet make_scene_pairs(std::mt19937_64& rng, const geometry::RigidMotion& T_prev_cur, std::size_t n,
                                double noise_m, double outlier_fraction) {
  std::normal_distribution<double> noise(0.0, noise_m);
  const auto n_outliers = static_cast<std::size_t>(std::lround(outlier_fraction * static_cast<double>(n)));
  std::vector<bool> outlier(n, false);
  for (std::size_t i = 0; i < n_outliers; ++i) outlier[i] = true;
  std::shuffle(outlier.begin(), outlier.end(), rng);
  PairSet s;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p_cur = random_scene_point(rng);
    if (outlier[i]) {
      s.add(random_scene_point(rng), p_cur, 1.0, true);
    } else {
      const Eigen::Vector3d e(noise(rng), noise(rng), noise(rng));
      s.add(T_prev_cur.apply(p_cur) + (noise_m > 0.0 ? e : Eigen::Vector3d::Zero()), p_cur);
    }
  }
  return s;
}

inline std::vector<uint32_t> all_indices(std::size_t n) {
  std::vector<uint32_t> idx(n);
  for (std::size_t i = 0; i < n; ++i) idx[i] = static_cast<uint32_t>(i);
  return idx;
}

inline double translation_error_m(const geometry::RigidMotion& a, const geometry::RigidMotion& b) {
  return (a.t_prev_cur - b.t_prev_cur).norm();
}

inline double rotation_error_rad(const geometry::RigidMotion& a, const geometry::RigidMotion& b) {
  return geometry::rotation_angle_between(a.R_prev_cur, b.R_prev_cur);
}

}  // namespace lvo::test
