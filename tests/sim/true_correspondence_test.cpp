// Issue 8 (feature pipelines under-estimate the per-step translation on simulated data): the
// stages after the frontend, isolated on TRUE correspondences. Two scans of the urban scene are
// simulated at known poses (noise-free, no motion during the sweep); a point is taken on the
// scene along the ray of a continuous pixel of the first scan, projected into the second scan's
// continuous pixel grid (both through the reader's XYZ LUT), both pixels are lifted, and the
// closed-form rigid solve must give the true step. This pins the sub-pixel convention of the
// lift ((0.5, 0.5) = centre of pixel (row 0, column 0)), its bilinear interpolation, the
// simulator's rendering pose and the ground-truth convention: together they are within ~1 mm of
// the true step, so the pipelines' translation deficit (2-15 mm per step on the same motions)
// comes from the 2D matches. The last test shows the scale of that: image motion shortened by
// 10 % gives ~7 % less translation and no rotation error.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "lvo/lift.hpp"
#include "lvo/ouster/xyz_lut.hpp"
#include "lvo/sim/recording.hpp"
#include "lvo/sim/scene_builders.hpp"
#include "lvo/sim/trajectory.hpp"
#include "sim_test_helpers.hpp"
#include "support/test_data.hpp"

namespace {

using namespace lvo;
using namespace lvo::sim;
using Eigen::Vector2d;
using Eigen::Vector3d;

/// Continuous destaggered pixel coordinates (u = column, v = row, centres at +0.5) to rays and
/// back, with the reader's LUT: the ray of (u, v) is the bilinear mix of its 2x2 pixel centres'
/// beams, as an image tracker's sub-pixel position interpolates between samples.
class PixelRays {
 public:
  explicit PixelRays(const SensorInfo& s)
      : s_(s), lut_(ouster::make_xyz_lut(s)), H_(s.pixels_per_column), W_(s.columns_per_frame) {
    const auto& b = s.beam_to_lidar_transform;
    beam_offset_m_ = 0.001 * (b[11] == 0.0 ? b[3] : std::hypot(b[3], b[11]));
  }

  /// Origin and unit direction of the ray through (u, v), os_sensor frame.
  std::pair<Vector3d, Vector3d> ray(double u, double v) const {
    const double x = u - 0.5, y = std::clamp(v - 0.5, 0.0, static_cast<double>(H_ - 1));
    const int c0 = static_cast<int>(std::floor(x)), r0 = static_cast<int>(std::floor(y));
    const int r1 = std::min(r0 + 1, H_ - 1);
    const double fx = x - c0, fy = y - r0;
    const std::array<int, 4> rows{r0, r0, r1, r1}, cols{c0, c0 + 1, c0, c0 + 1};
    const std::array<double, 4> w{(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
    Vector3d origin = Vector3d::Zero(), dir = Vector3d::Zero();
    for (int k = 0; k < 4; ++k) {
      const auto [d, o] = beam(rows[k], cols[k]);
      dir += w[k] * d;
      origin += w[k] * (o + beam_offset_m_ * d);  // where the sensor's beam starts
    }
    return {origin, dir.normalized()};
  }

  /// The continuous pixel whose ray passes through p (inverse of ray()), or nullopt outside
  /// the rows' centres.
  std::optional<Vector2d> project(const Vector3d& p) const {
    // Start: the nearest beam by elevation, the column from the encoder angle (lidar frame).
    Eigen::Matrix3d R_sensor_lidar;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R_sensor_lidar(r, c) = s_.lidar_to_sensor_transform[4 * r + c];
    const Vector3d q = R_sensor_lidar.transpose() * p;
    const double elevation_deg = std::asin(q.normalized().z()) * 180.0 / std::numbers::pi;
    int row = 0;
    for (int i = 1; i < H_; ++i)
      if (std::abs(s_.beam_altitude_angles_deg[i] - elevation_deg) < std::abs(s_.beam_altitude_angles_deg[row] - elevation_deg))
        row = i;
    const double azimuth = std::atan2(q.y(), q.x()) + 2 * std::numbers::pi * s_.beam_azimuth_angles_deg[row] / 360.0;
    const double m = W_ * (1.0 - azimuth / (2 * std::numbers::pi));
    double u = std::fmod(m + s_.pixel_shift_by_row[row], static_cast<double>(W_)) + 0.5, v = row + 0.5;
    // Newton on the bilinear mix of the angular offsets of p from the 2x2 beams.
    bool converged = false;
    for (int cell = 0; cell < 8 && !converged; ++cell) {
      const int c0 = static_cast<int>(std::floor(u - 0.5));
      const int r0 = std::clamp(static_cast<int>(std::floor(v - 0.5)), 0, H_ - 2);
      const Vector2d d00 = offset(p, r0, c0), d10 = offset(p, r0, c0 + 1), d01 = offset(p, r0 + 1, c0),
                     d11 = offset(p, r0 + 1, c0 + 1);
      double fx = u - 0.5 - c0, fy = v - 0.5 - r0;
      for (int it = 0; it < 8; ++it) {
        const Vector2d f = (1 - fx) * (1 - fy) * d00 + fx * (1 - fy) * d10 + (1 - fx) * fy * d01 + fx * fy * d11;
        Eigen::Matrix2d J;
        J.col(0) = (1 - fy) * (d10 - d00) + fy * (d11 - d01);
        J.col(1) = (1 - fx) * (d01 - d00) + fx * (d11 - d10);
        const Vector2d step = J.inverse() * f;
        fx -= step.x();
        fy -= step.y();
      }
      u = c0 + 0.5 + fx;
      v = r0 + 0.5 + fy;
      const Vector2d f = (1 - fx) * (1 - fy) * d00 + fx * (1 - fy) * d10 + (1 - fx) * fy * d01 + fx * fy * d11;
      converged = fx >= -1e-6 && fx <= 1 + 1e-6 && fy >= -1e-6 && fy <= 1 + 1e-6 && f.norm() < 1e-9;
    }
    if (!converged || !(v >= 0.5 && v <= H_ - 0.5)) return std::nullopt;
    u = std::fmod(u, static_cast<double>(W_));
    if (u < 0) u += W_;
    return Vector2d(u, v);
  }

 private:
  std::pair<Vector3d, Vector3d> beam(int row, int col) const {
    col = ((col % W_) + W_) % W_;
    const int m = ((col - s_.pixel_shift_by_row[row]) % W_ + W_) % W_;
    const std::size_t k = static_cast<std::size_t>(row) * W_ + m;
    return {{lut_.direction[3 * k], lut_.direction[3 * k + 1], lut_.direction[3 * k + 2]},
            {lut_.offset_m[3 * k], lut_.offset_m[3 * k + 1], lut_.offset_m[3 * k + 2]}};
  }
  /// (azimuth, elevation) of p seen from beam (row, col)'s line, minus the beam's own, rad.
  Vector2d offset(const Vector3d& p, int row, int col) const {
    const auto [d, o] = beam(row, col);
    const Vector3d q = (p - o).normalized();
    double da = std::atan2(q.y(), q.x()) - std::atan2(d.y(), d.x());
    da = std::remainder(da, 2 * std::numbers::pi);
    return {da, std::asin(q.z()) - std::asin(d.z())};
  }

  const SensorInfo& s_;
  ouster::XyzLut lut_;
  int H_, W_;
  double beam_offset_m_ = 0;
};

/// Two scans of a straight constant-velocity move through the urban scene, along the walk
/// route's first heading; yaw_offset_rad turns the sensor (pi/2: the motion is lateral).
struct TwoScans {
  std::unique_ptr<Scene> scene;
  Eigen::Isometry3d T_world_prev, T_world_cur;
  std::vector<LidarScan> scans;
};

TwoScans simulate_two_scans(double speed_mps, double yaw_offset_rad) {
  TwoScans out;
  out.scene = build_scene(SceneKind::Urban, 1);
  const Trajectory walk = make_trajectory(TrajectoryKind::Walk, *out.scene, 10.0, 1);
  const Eigen::Isometry3d T0 = walk.T_world_sensor(0.0);
  Vector3d heading = walk.T_world_sensor(0.5).translation() - T0.translation();
  heading.z() = 0;
  heading.normalize();
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  start.translation() = T0.translation();
  start.linear() = Eigen::AngleAxisd(std::atan2(heading.y(), heading.x()) + yaw_offset_rad, Vector3d::UnitZ()).toRotationMatrix();
  const Trajectory line = constant_velocity_trajectory(start, speed_mps * heading);
  SensorModelOptions o;
  o.noise = false;
  o.motion_during_sweep = false;
  o.operator_body = false;
  o.ambient_rays = 1;
  o.threads = 2;
  const SensorModel model(lvo::sim::test::nominal_sensor(), *out.scene, line, o, 1);
  lvo::test::TempDir dir("lvo_true_corr");
  const SimSummary s = write_simulated_recording(model, 2, dir.path().string(), "true correspondences");
  out.scans = lvo::sim::test::read_scans(s.files.pcap, s.files.json);
  out.T_world_prev = model.T_world_sensor(model.column_timestamp_ns(0, 0));
  out.T_world_cur = model.T_world_sensor(model.column_timestamp_ns(1, 0));
  return out;
}

struct Correspondence {
  Vector2d px_prev, px_cur;      ///< continuous pixels
  Vector3d true_prev, true_cur;  ///< the scene point in each scan's os_sensor frame
};

/// Scene points seen by both scans, on a grid of sub-pixel positions of the first scan.
std::vector<Correspondence> true_correspondences(const TwoScans& t) {
  const PixelRays rays(*t.scans[0].sensor);
  RayScratch scratch = t.scene->make_scratch();
  const Eigen::Isometry3d T_cur_world = t.T_world_cur.inverse(), T_prev_world = t.T_world_prev.inverse();
  std::vector<Correspondence> out;
  const int H = t.scans[0].height, W = t.scans[0].width;
  int i = 0;
  for (int row = 2; row < H - 2; row += 2)
    for (int col = 0; col < W; col += 4, ++i) {
      // Fractions of the golden-ratio sequences: every sub-pixel phase, deterministically.
      const double u = col + std::fmod(0.5 + 0.6180339887 * i, 1.0), v = row + std::fmod(0.5 + 0.4142135624 * i, 1.0);
      const auto [o, d] = rays.ray(u, v);
      const Ray ray_world{t.T_world_prev * o, t.T_world_prev.linear() * d};
      SurfaceHit hit;
      if (!t.scene->intersect(ray_world, 1e-4, 150.0, hit, scratch)) continue;
      const Vector3d X = ray_world.origin + hit.t * ray_world.dir;
      const Vector3d X_cur = T_cur_world * X;
      const auto px_cur = rays.project(X_cur);
      if (!px_cur) continue;
      // Visible from the second pose too: its ray through px_cur meets this very point.
      const auto [o2, d2] = rays.ray(px_cur->x(), px_cur->y());
      const Ray back{t.T_world_cur * o2, t.T_world_cur.linear() * d2};
      SurfaceHit hit2;
      if (!t.scene->intersect(back, 1e-4, 150.0, hit2, scratch) ||
          (back.origin + hit2.t * back.dir - X).norm() > 0.005 + 1e-4 * hit.t)
        continue;
      out.push_back({{u, v}, *px_cur, T_prev_world * X, X_cur});
    }
  return out;
}

struct SolveResult {
  std::size_t lifted = 0;
  double median_point_error_m = 0;  ///< |lifted - true| over both ends
  Eigen::Isometry3d T_prev_cur = Eigen::Isometry3d::Identity();
};

/// Lifts both ends (cur pushed `flow_scale` of the way from px_prev to px_cur: 1 = the truth)
/// and solves p_prev = T p_cur in closed form, weighted by lift_weight as the pipeline's solver.
SolveResult lift_and_solve(const TwoScans& t, const std::vector<Correspondence>& corr, const LiftOptions& lift,
                           double flow_scale = 1.0) {
  const int W = t.scans[0].width;
  std::vector<Vector3d> prev, cur;
  std::vector<double> errors, weights;
  for (const Correspondence& c : corr) {
    double du = std::remainder(c.px_cur.x() - c.px_prev.x(), static_cast<double>(W));
    const Vector2d px_cur = c.px_prev + flow_scale * Vector2d(du, c.px_cur.y() - c.px_prev.y());
    const LiftedPixel p = lift_pixel_detailed(t.scans[0], static_cast<float>(c.px_prev.x()), static_cast<float>(c.px_prev.y()), lift);
    const LiftedPixel q = lift_pixel_detailed(t.scans[1], static_cast<float>(px_cur.x()), static_cast<float>(px_cur.y()), lift);
    if (p.outcome != LiftOutcome::lifted || q.outcome != LiftOutcome::lifted) continue;
    prev.push_back(p.xyz_m);
    cur.push_back(q.xyz_m);
    weights.push_back(lift_weight(p.range_m, q.range_m, lift));
    errors.push_back((p.xyz_m - c.true_prev).norm());
    errors.push_back((q.xyz_m - c.true_cur).norm());
  }
  SolveResult r;
  r.lifted = prev.size();
  if (prev.size() < 3) return r;
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  r.median_point_error_m = errors[errors.size() / 2];
  Vector3d mean_prev = Vector3d::Zero(), mean_cur = Vector3d::Zero();
  double weight_sum = 0;
  for (std::size_t i = 0; i < cur.size(); ++i) {
    mean_prev += weights[i] * prev[i];
    mean_cur += weights[i] * cur[i];
    weight_sum += weights[i];
  }
  mean_prev /= weight_sum;
  mean_cur /= weight_sum;
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < cur.size(); ++i) S += weights[i] * (prev[i] - mean_prev) * (cur[i] - mean_cur).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) D(2, 2) = -1;
  r.T_prev_cur.linear() = svd.matrixU() * D * svd.matrixV().transpose();
  r.T_prev_cur.translation() = mean_prev - r.T_prev_cur.linear() * mean_cur;
  return r;
}

double angle_deg(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

class TrueCorrespondences : public ::testing::TestWithParam<std::pair<double, double>> {};

// Forward and lateral, at walking speed and slowly (a bias toward zero image motion shows most at
// small steps). The lift and the solve must give the true step in both directions.
TEST_P(TrueCorrespondences, LiftAndClosedFormSolveRecoverTheTrueStep) {
  const auto [speed_mps, yaw_offset_rad] = GetParam();
  const TwoScans t = simulate_two_scans(speed_mps, yaw_offset_rad);
  ASSERT_EQ(t.scans.size(), 2u);
  const std::vector<Correspondence> corr = true_correspondences(t);
  ASSERT_GT(corr.size(), 2000u);
  const Eigen::Isometry3d T_true = t.T_world_prev.inverse() * t.T_world_cur;
  const Vector3d t_true = T_true.translation();
  ASSERT_NEAR(t_true.norm(), 0.1 * speed_mps, 1e-6);

  for (const bool subpixel : {true, false}) {
    SCOPED_TRACE(subpixel ? "bilinear sub-pixel lift" : "nearest-pixel lift");
    LiftOptions lift;
    lift.subpixel = subpixel;
    const SolveResult r = lift_and_solve(t, corr, lift);
    ASSERT_GT(r.lifted, corr.size() / 2);
    // Half a pixel off (the wrong centre convention) would be ~3 cm at 10 m; the bilinear lift
    // is at the range quantisation (1 mm), the nearest pixel at its half-pixel rounding.
    EXPECT_LT(r.median_point_error_m, subpixel ? 0.001 : 0.06);
    // Measured: within 1.2 mm per step (0.3-1 % at 1.2 m/s), either lift, either direction;
    // the feature pipelines are 2-15 mm short on these steps.
    const Vector3d t_est = r.T_prev_cur.translation();
    EXPECT_NEAR(t_est.dot(t_true.normalized()), t_true.norm(), 0.002) << "translation along the step";
    EXPECT_LT((t_est - t_true).norm(), 0.002);
    EXPECT_LT(angle_deg(r.T_prev_cur.linear().transpose() * T_true.linear()), 0.01);
  }
}

INSTANTIATE_TEST_SUITE_P(Walk, TrueCorrespondences,
                         ::testing::Values(std::make_pair(1.2, 0.0), std::make_pair(1.2, std::numbers::pi / 2),
                                           std::make_pair(0.4, 0.0)));

// What a frontend bias does: the same correspondences with the image motion shortened by 10 %
// (cur pixels pulled towards prev's) give ~7 % less translation (measured 0.927; the range
// change of each point still carries its share), while the rotation stays exact: the
// signature of issue 8.
TEST(TrueCorrespondencesBias, ImageMotionShortenedByTenPercentShortensTheTranslation) {
  const TwoScans t = simulate_two_scans(1.2, 0.0);
  const std::vector<Correspondence> corr = true_correspondences(t);
  const Eigen::Isometry3d T_true = t.T_world_prev.inverse() * t.T_world_cur;
  const SolveResult r = lift_and_solve(t, corr, LiftOptions{}, 0.9);
  const double scale = r.T_prev_cur.translation().dot(T_true.translation().normalized()) / T_true.translation().norm();
  EXPECT_LT(scale, 0.95);
  EXPECT_GT(scale, 0.8);
  EXPECT_LT(angle_deg(r.T_prev_cur.linear().transpose() * T_true.linear()), 0.1);
}

}  // namespace
