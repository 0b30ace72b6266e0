// compute_drift against a straightforward reimplementation of the KITTI odometry devkit's
// evaluate_odometry.cpp (calcSequenceErrors), written here with plain arrays and a general
// Gauss-Jordan inverse like the devkit's Matrix class, independent of the library's helpers.
// (The devkit keeps distances and errors in float; this copy uses double so the comparison
// can be exact to rounding.)
#include <array>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "lvo/eval/metrics.hpp"
#include "synthetic_trajectories.hpp"

namespace lvo::test {
namespace {

using Mat = std::array<std::array<double, 4>, 4>;

Mat to_mat(const Eigen::Matrix4d& T) {
  Mat m{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[r][c] = T(r, c);
  return m;
}

Mat multiply(const Mat& a, const Mat& b) {
  Mat m{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      for (int k = 0; k < 4; ++k) m[r][c] += a[r][k] * b[k][c];
  return m;
}

/// Matrix::inv of the devkit: Gauss-Jordan elimination with partial pivoting.
Mat inverse(Mat a) {
  Mat inv{};
  for (int i = 0; i < 4; ++i) inv[i][i] = 1;
  for (int col = 0; col < 4; ++col) {
    int pivot = col;
    for (int r = col + 1; r < 4; ++r)
      if (std::abs(a[r][col]) > std::abs(a[pivot][col])) pivot = r;
    std::swap(a[col], a[pivot]);
    std::swap(inv[col], inv[pivot]);
    const double p = a[col][col];
    for (int c = 0; c < 4; ++c) {
      a[col][c] /= p;
      inv[col][c] /= p;
    }
    for (int r = 0; r < 4; ++r) {
      if (r == col) continue;
      const double f = a[r][col];
      for (int c = 0; c < 4; ++c) {
        a[r][c] -= f * a[col][c];
        inv[r][c] -= f * inv[col][c];
      }
    }
  }
  return inv;
}

struct DevkitError {
  int first_frame;
  double r_err, t_err, len;
};

std::vector<double> trajectory_distances(const std::vector<Mat>& poses) {
  std::vector<double> dist{0};
  for (size_t i = 1; i < poses.size(); ++i) {
    const double dx = poses[i - 1][0][3] - poses[i][0][3], dy = poses[i - 1][1][3] - poses[i][1][3],
                 dz = poses[i - 1][2][3] - poses[i][2][3];
    dist.push_back(dist[i - 1] + std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  return dist;
}

int last_frame_from_segment_length(const std::vector<double>& dist, int first_frame, double len) {
  for (int i = first_frame; i < static_cast<int>(dist.size()); ++i)
    if (dist[i] > dist[first_frame] + len) return i;
  return -1;
}

std::vector<DevkitError> calc_sequence_errors(const std::vector<Mat>& poses_gt, const std::vector<Mat>& poses_result,
                                              const std::vector<double>& lengths) {
  std::vector<DevkitError> err;
  const int step_size = 10;
  const std::vector<double> dist = trajectory_distances(poses_gt);
  for (int first_frame = 0; first_frame < static_cast<int>(poses_gt.size()); first_frame += step_size) {
    for (double len : lengths) {
      const int last_frame = last_frame_from_segment_length(dist, first_frame, len);
      if (last_frame == -1) continue;
      const Mat pose_delta_gt = multiply(inverse(poses_gt[first_frame]), poses_gt[last_frame]);
      const Mat pose_delta_result = multiply(inverse(poses_result[first_frame]), poses_result[last_frame]);
      const Mat pose_error = multiply(inverse(pose_delta_result), pose_delta_gt);
      const double d = 0.5 * (pose_error[0][0] + pose_error[1][1] + pose_error[2][2] - 1.0);
      const double r_err = std::acos(std::max(std::min(d, 1.0), -1.0));
      const double t_err = std::sqrt(pose_error[0][3] * pose_error[0][3] + pose_error[1][3] * pose_error[1][3] +
                                     pose_error[2][3] * pose_error[2][3]);
      err.push_back({first_frame, r_err / len, t_err / len, len});
    }
  }
  return err;
}

/// GT: a wandering 3D path, about 1.2 m per frame. Estimate: the same steps with noise.
void generate(size_t n, unsigned seed, std::vector<Eigen::Matrix4d>& gt, std::vector<Eigen::Matrix4d>& est) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<Eigen::Matrix4d> gt_steps, est_steps;
  for (size_t i = 0; i + 1 < n; ++i) {
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.05 * noise(rng), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.01 * noise(rng), Eigen::Vector3d::UnitY())).toRotationMatrix();
    const Eigen::Matrix4d step = pose(R, Eigen::Vector3d(1.2 + 0.1 * noise(rng), 0.05 * noise(rng), 0.02 * noise(rng)));
    const Eigen::Matrix3d dR = (Eigen::AngleAxisd(0.003 * noise(rng), Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(0.002 * noise(rng), Eigen::Vector3d::UnitX())).toRotationMatrix();
    gt_steps.push_back(step);
    est_steps.push_back(step * pose(dR, Eigen::Vector3d(0.01 * noise(rng), 0.01 * noise(rng), 0.005 * noise(rng))));
  }
  gt = integrate(gt_steps);
  est = integrate(est_steps);
}

void expect_matches_devkit(size_t n, unsigned seed, const std::vector<double>& lengths) {
  std::vector<Eigen::Matrix4d> gt, est;
  generate(n, seed, gt, est);
  std::vector<Mat> gt_m, est_m;
  for (size_t i = 0; i < n; ++i) {
    gt_m.push_back(to_mat(gt[i]));
    est_m.push_back(to_mat(est[i]));
  }
  const std::vector<DevkitError> reference = calc_sequence_errors(gt_m, est_m, lengths);
  const eval::Drift d = eval::compute_drift(gt, est, lengths, 10);
  ASSERT_GT(reference.size(), 20u);
  ASSERT_EQ(d.entries.size(), reference.size());
  double t_sum = 0, r_sum = 0;
  for (size_t k = 0; k < reference.size(); ++k) {
    EXPECT_EQ(d.entries[k].first, static_cast<size_t>(reference[k].first_frame)) << k;
    EXPECT_DOUBLE_EQ(d.entries[k].length_m, reference[k].len) << k;
    EXPECT_NEAR(d.entries[k].t_err, reference[k].t_err, 1e-10) << k;
    EXPECT_NEAR(d.entries[k].r_err_rad_per_m, reference[k].r_err, 1e-9) << k;
    t_sum += reference[k].t_err;
    r_sum += reference[k].r_err;
  }
  const double n_err = static_cast<double>(reference.size());
  EXPECT_NEAR(d.t_pct, 100.0 * t_sum / n_err, 1e-9);
  EXPECT_NEAR(d.r_deg_per_m, r_sum / n_err * 180.0 / kPi, 1e-8);
  // Per length: the mean of that length's entries.
  for (const eval::DriftLength& l : d.per_length) {
    double s = 0;
    size_t c = 0;
    for (const DevkitError& e : reference)
      if (e.len == l.length_m) {
        s += e.t_err;
        ++c;
      }
    EXPECT_EQ(l.count, c) << l.length_m;
    if (c) {
      EXPECT_NEAR(l.t_pct, 100.0 * s / c, 1e-9) << l.length_m;
    }
  }
}

TEST(DriftDevkit, HandheldLengthsAgreeWithTheDevkitProcedure) {
  expect_matches_devkit(400, 7, eval::handheld_segment_lengths_m());
}

TEST(DriftDevkit, KittiLengthsAgreeWithTheDevkitProcedure) {
  expect_matches_devkit(1000, 11, eval::kitti_segment_lengths_m());
}

}  // namespace
}  // namespace lvo::test
