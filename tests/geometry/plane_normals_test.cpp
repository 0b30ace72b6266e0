// Image-neighbourhood normals of p2plane (plane_normals.hpp) on a synthetic organized scan of a
// wall 1.2 m beside the sensor (a corridor wall), with range noise: adjacent pixels there are
// ~7 mm apart, so differences of neighbours one pixel away scatter the normal by tens of
// degrees; with normal_min_baseline_m the step grows at short range and the scatter drops.
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "lvo/p2plane/organized_cloud.hpp"
#include "lvo/p2plane/plane_normals.hpp"

namespace {

using lvo::p2plane::NormalOptions;
using lvo::p2plane::OrganizedCloud;
using lvo::p2plane::PlaneNormals;

/// 1024 x 64 grid, 0.35 deg between columns and between rows (+-11 deg elevation); the wall
/// y = -1.2 m (right of the sensor) seen by the columns looking at it, Gaussian range noise.
struct WallScan {
  static constexpr int kH = 64, kW = 1024;
  static constexpr double kWallY_m = -1.2;
  std::vector<float> xyz, range;
  std::vector<uint8_t> valid;

  explicit WallScan(double noise_m) : xyz(3 * kH * kW, 0.0f), range(kH * kW, 0.0f), valid(kH * kW, 0) {
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, noise_m);
    const double step_rad = 2.0 * std::numbers::pi / kW;
    for (int r = 0; r < kH; ++r)
      for (int c = 0; c < kW; ++c) {
        const double azimuth = std::numbers::pi - c * step_rad;  // column 0 behind, decreasing
        const double elevation = (kH / 2 - r) * step_rad;
        const Eigen::Vector3d d(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                                std::sin(elevation));
        if (d.y() > -0.5) continue;  // only the part of the wall within 67 deg of its normal
        const double true_range = kWallY_m / d.y();
        const double measured = true_range + noise(rng);
        const std::size_t i = static_cast<std::size_t>(r) * kW + c;
        for (int k = 0; k < 3; ++k) xyz[3 * i + k] = static_cast<float>(measured * d[k]);
        range[i] = static_cast<float>(measured);
        valid[i] = 1;
      }
  }
  OrganizedCloud cloud() const { return {kH, kW, xyz.data(), range.data(), valid.data()}; }
};

/// RMS angle [deg] between the estimated normals and the wall's (0, 1, 0), over the wall pixels
/// the options give a normal for; `count` = how many.
double rms_normal_error_deg(const WallScan& scan, const NormalOptions& options, int& count) {
  PlaneNormals normals;
  const OrganizedCloud cloud = scan.cloud();
  normals.reset(cloud, options);
  double sum = 0.0;
  count = 0;
  for (int r = 8; r < WallScan::kH - 8; ++r)
    for (int c = 0; c < WallScan::kW; ++c) {
      if (!cloud.is_valid(cloud.index(r, c))) continue;
      const Eigen::Vector3f* n = normals.at(r, c);
      if (!n) continue;
      const double cos_angle = std::clamp(static_cast<double>(n->y()), -1.0, 1.0);
      const double angle_deg = std::acos(cos_angle) * 180.0 / std::numbers::pi;
      sum += angle_deg * angle_deg;
      ++count;
    }
  return count > 0 ? std::sqrt(sum / count) : 0.0;
}

TEST(P2PlaneNormals, AMinimumBaselineCutsTheScatterOfNearWallNormals) {
  const WallScan scan(0.008);  // 8 mm range noise
  NormalOptions adjacent;      // step 1 px everywhere
  adjacent.plane_tolerance_m = 1.0;  // judge the normals, not the planarity gate
  NormalOptions baseline = adjacent;
  baseline.min_baseline_m = 0.1;
  int n_adjacent = 0, n_baseline = 0;
  const double e_adjacent = rms_normal_error_deg(scan, adjacent, n_adjacent);
  const double e_baseline = rms_normal_error_deg(scan, baseline, n_baseline);
  std::printf("wall at 1.2 m, 8 mm noise: normal RMS error %.1f deg (1 px, %d normals), %.1f deg (0.1 m baseline, %d)\n",
              e_adjacent, n_adjacent, e_baseline, n_baseline);
  ASSERT_GT(n_adjacent, 1000);
  ASSERT_GT(n_baseline, 1000);
  EXPECT_GT(e_adjacent, 15.0) << "one-pixel differences at 1-3 m should scatter by tens of degrees";
  EXPECT_LT(e_baseline, 0.5 * e_adjacent);
}

TEST(P2PlaneNormals, WithoutNoiseBothGiveTheWallsNormal) {
  const WallScan scan(0.0);
  NormalOptions baseline;
  baseline.min_baseline_m = 0.1;
  int n = 0;
  EXPECT_LT(rms_normal_error_deg(scan, NormalOptions{}, n), 0.1);
  EXPECT_GT(n, 1000);
  EXPECT_LT(rms_normal_error_deg(scan, baseline, n), 0.1);
  EXPECT_GT(n, 1000);
}

}  // namespace
