// Lifting 2D pixel positions to 3D through a hand-built organized scan (synthetic_scan.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "lvo/lift.hpp"
#include "synthetic_scan.hpp"

namespace {

using lvo::LiftOptions;
using lvo::LiftOutcome;
using lvo::test::scan_xyz;
using L = lvo::test::SyntheticScanLayout;

/// Centre of pixel (row, col) in correspondence coordinates (u = column, v = row).
float u_of(int col) { return static_cast<float>(col) + 0.5f; }
float v_of(int row) { return static_cast<float>(row) + 0.5f; }

bool next_to_depth_edge(int col) {
  return col == L::kObjectFirstCol - 1 || col == L::kObjectFirstCol || col == L::kObjectLastCol ||
         col == L::kObjectLastCol + 1;
}

void expect_near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol) {
  EXPECT_LT((a - b).norm(), tol) << "got " << a.transpose() << " expected " << b.transpose();
}

TEST(Lift, PixelCentresLiftToTheirOwnXyzExactly) {
  const lvo::LidarScan scan = lvo::test::make_synthetic_scan();
  const LiftOptions options;
  int lifted = 0;
  for (int row = 0; row < L::kHeight; ++row) {
    for (int col = 0; col < L::kWidth; ++col) {
      const auto p = lvo::lift_pixel_detailed(scan, u_of(col), v_of(row), options);
      if (L::no_return(row, col)) {
        EXPECT_EQ(p.outcome, LiftOutcome::invalid) << row << "," << col;
      } else if (next_to_depth_edge(col)) {
        EXPECT_EQ(p.outcome, LiftOutcome::discontinuity) << row << "," << col;
      } else {
        ASSERT_EQ(p.outcome, LiftOutcome::lifted) << row << "," << col;
        EXPECT_EQ(p.xyz_m, scan_xyz(scan, row, col)) << row << "," << col;  // bilinear weight 1: exact
        ++lifted;
      }
    }
  }
  EXPECT_EQ(lifted, L::kHeight * (L::kWidth - 4) - 13);
}

TEST(Lift, HalfPixelPositionsInterpolateAndStayOnThePlane) {
  const lvo::LidarScan scan = lvo::test::make_synthetic_scan();
  const LiftOptions options;
  const int row = 6, col = 22;  // inside the object plane
  // Corner shared by four pixel centres: their mean.
  const auto corner = lvo::lift_pixel_detailed(scan, static_cast<float>(col + 1), static_cast<float>(row + 1), options);
  ASSERT_EQ(corner.outcome, LiftOutcome::lifted);
  EXPECT_TRUE(corner.interpolated);
  const Eigen::Vector3d mean4 = 0.25 * (scan_xyz(scan, row, col) + scan_xyz(scan, row, col + 1) +
                                        scan_xyz(scan, row + 1, col) + scan_xyz(scan, row + 1, col + 1));
  expect_near(corner.xyz_m, mean4, 1e-12);
  // Affine combinations of points of a plane stay on it (to float precision of the scan).
  EXPECT_NEAR(corner.xyz_m.dot(L::object_normal()), L::kObjectDistanceM, 1e-5);

  // Between two horizontal neighbours, at a quarter: 3/4 of the left one.
  const auto quarter = lvo::lift_pixel(scan, static_cast<float>(col + 0.75), v_of(row), options);
  ASSERT_TRUE(quarter.has_value());
  expect_near(*quarter, 0.75 * scan_xyz(scan, row, col) + 0.25 * scan_xyz(scan, row, col + 1), 1e-12);

  // Without sub-pixel the same position gives the nearest pixel.
  LiftOptions nearest = options;
  nearest.subpixel = false;
  const auto snapped = lvo::lift_pixel_detailed(scan, static_cast<float>(col + 0.75), v_of(row), nearest);
  ASSERT_EQ(snapped.outcome, LiftOutcome::lifted);
  EXPECT_FALSE(snapped.interpolated);
  EXPECT_EQ(snapped.xyz_m, scan_xyz(scan, row, col));
}

TEST(Lift, BottomAndTopHalfRowsInterpolateAlongUOnly) {
  const lvo::LidarScan scan = lvo::test::make_synthetic_scan();
  const auto bottom = lvo::lift_pixel(scan, 11.0f, 15.9f, LiftOptions{});
  ASSERT_TRUE(bottom.has_value());
  expect_near(*bottom, 0.5 * (scan_xyz(scan, 15, 10) + scan_xyz(scan, 15, 11)), 1e-12);
  const auto top = lvo::lift_pixel(scan, 11.0f, 0.1f, LiftOptions{});
  ASSERT_TRUE(top.has_value());
  expect_near(*top, 0.5 * (scan_xyz(scan, 0, 10) + scan_xyz(scan, 0, 11)), 1e-12);
}

TEST(Lift, DepthDiscontinuitiesAreRejectedAndTheThresholdIsWhatRejectsThem) {
  const lvo::LidarScan scan = lvo::test::make_synthetic_scan();
  const LiftOptions options;
  // Straddling the left edge of the object, a quarter pixel either side of the boundary.
  for (const float u : {19.75f, 20.25f, 20.5f, 19.5f}) {
    EXPECT_EQ(lvo::lift_pixel_detailed(scan, u, 5.5f, options).outcome, LiftOutcome::discontinuity) << u;
  }
  // Once the nearest pixel is an inner one (column 21), the 2x2 (columns 20, 21) lies on the
  // object and interpolation may use the edge pixel.
  const auto inner = lvo::lift_pixel_detailed(scan, 21.0f, 5.5f, options);
  ASSERT_EQ(inner.outcome, LiftOutcome::lifted);
  EXPECT_TRUE(inner.interpolated);
  expect_near(inner.xyz_m, 0.5 * (scan_xyz(scan, 5, 20) + scan_xyz(scan, 5, 21)), 1e-12);
  // Accepting a 2.5x range jump turns the rejection off: interpolation across the edge.
  LiftOptions lax = options;
  lax.max_depth_jump_fraction = 2.0;
  const auto across = lvo::lift_pixel_detailed(scan, 20.0f, 5.5f, lax);
  ASSERT_EQ(across.outcome, LiftOutcome::lifted);
  expect_near(across.xyz_m, 0.5 * (scan_xyz(scan, 5, 19) + scan_xyz(scan, 5, 20)), 1e-12);
}

TEST(Lift, InvalidPixelsAreRejectedButTheirNeighboursFallBackToNearest) {
  const lvo::LidarScan scan = lvo::test::make_synthetic_scan();
  const LiftOptions options;
  EXPECT_EQ(lvo::lift_pixel_detailed(scan, u_of(50), v_of(8), options).outcome, LiftOutcome::invalid);
  EXPECT_EQ(lvo::lift_pixel_detailed(scan, 50.9f, 8.1f, options).outcome, LiftOutcome::invalid);
  EXPECT_EQ(lvo::lift_pixel_detailed(scan, u_of(42), v_of(0), options).outcome, LiftOutcome::invalid);
  // (u, v) = (50.25, 7.75): the 2x2 holds the invalid pixel (8, 50), the nearest (7, 50) is valid.
  const auto fallback = lvo::lift_pixel_detailed(scan, 50.25f, 7.75f, options);
  ASSERT_EQ(fallback.outcome, LiftOutcome::lifted);
  EXPECT_FALSE(fallback.interpolated);
  EXPECT_EQ(fallback.xyz_m, scan_xyz(scan, 7, 50));
}

TEST(Lift, UWrapsAcrossTheSeam) {
  const lvo::LidarScan scan = lvo::test::make_synthetic_scan();
  const LiftOptions options;
  const int row = 9;
  const Eigen::Vector3d last = scan_xyz(scan, row, L::kWidth - 1), first = scan_xyz(scan, row, 0);
  // u = 63.75 lies between the centres of column 63 (63.5) and column 0 (64.5 == 0.5).
  const auto right = lvo::lift_pixel(scan, 63.75f, v_of(row), options);
  ASSERT_TRUE(right.has_value());
  expect_near(*right, 0.75 * last + 0.25 * first, 1e-12);
  const auto left = lvo::lift_pixel(scan, 0.25f, v_of(row), options);
  ASSERT_TRUE(left.has_value());
  expect_near(*left, 0.25 * last + 0.75 * first, 1e-12);
  // Whole turns either way land on the same place.
  for (const float u : {-0.25f, 127.75f, -64.25f}) {
    const auto wrapped = lvo::lift_pixel(scan, u, v_of(row), options);
    ASSERT_TRUE(wrapped.has_value()) << u;
    expect_near(*wrapped, 0.75 * last + 0.25 * first, 1e-12);
  }
  EXPECT_EQ(*lvo::lift_pixel(scan, 64.5f, v_of(row), options), first);

  // Column 63 is a 4-neighbour of column 0: a depth edge across the seam is seen.
  lvo::LidarScan edged = scan;
  edged.range_m[static_cast<std::size_t>(row) * L::kWidth + (L::kWidth - 1)] *= 0.5f;
  EXPECT_EQ(lvo::lift_pixel_detailed(edged, u_of(0), v_of(row), options).outcome, LiftOutcome::discontinuity);
  EXPECT_EQ(lvo::lift_pixel_detailed(edged, u_of(1), v_of(row), options).outcome, LiftOutcome::lifted);
}

TEST(Lift, RowsOutsideTheImageAndNonFiniteCoordinatesAreRejected) {
  const lvo::LidarScan scan = lvo::test::make_synthetic_scan();
  const LiftOptions options;
  for (const float v : {-0.01f, 16.0f, 30.0f}) {
    EXPECT_EQ(lvo::lift_pixel_detailed(scan, 10.5f, v, options).outcome, LiftOutcome::outside_image) << v;
  }
  EXPECT_EQ(lvo::lift_pixel_detailed(scan, NAN, 3.0f, options).outcome, LiftOutcome::outside_image);
  EXPECT_EQ(lvo::lift_pixel_detailed(scan, INFINITY, 3.0f, options).outcome, LiftOutcome::outside_image);
  EXPECT_FALSE(lvo::lift_pixel(scan, 10.5f, 16.0f, options).has_value());
  EXPECT_TRUE(lvo::lift_pixel(scan, 10.5f, 15.99f, options).has_value());
}

TEST(Lift, RangeWindowIsApplied) {
  const lvo::LidarScan scan = lvo::test::make_synthetic_scan();
  LiftOptions options;
  options.min_range_m = 5.0;  // the object (~4 m) is too close, the cylinder (10 m) is fine
  EXPECT_EQ(lvo::lift_pixel_detailed(scan, u_of(23), v_of(4), options).outcome, LiftOutcome::out_of_range);
  EXPECT_EQ(lvo::lift_pixel_detailed(scan, u_of(5), v_of(4), options).outcome, LiftOutcome::lifted);
  options.min_range_m = 0.5;
  options.max_range_m = 9.0;
  EXPECT_EQ(lvo::lift_pixel_detailed(scan, u_of(5), v_of(4), options).outcome, LiftOutcome::out_of_range);
}

TEST(Lift, WeightFallsWithRangeAsDocumented) {
  LiftOptions options;
  options.weight_reference_range_m = 20.0;
  EXPECT_DOUBLE_EQ(lvo::lift_weight(0.0, 0.0, options), 1.0);
  EXPECT_DOUBLE_EQ(lvo::lift_weight(20.0, 20.0, options), 0.5);
  EXPECT_DOUBLE_EQ(lvo::lift_weight(0.0, 20.0, options), 2.0 / 3.0);
  EXPECT_LT(lvo::lift_weight(40.0, 40.0, options), lvo::lift_weight(10.0, 10.0, options));
  options.weight_reference_range_m = 0.0;
  EXPECT_DOUBLE_EQ(lvo::lift_weight(100.0, 100.0, options), 1.0);
}

TEST(Lift, CorrespondencesAreLiftedCountedAndTheBufferIsReused) {
  const lvo::LidarScan prev = lvo::test::make_synthetic_scan();
  const lvo::LidarScan cur = lvo::test::make_synthetic_scan();
  const LiftOptions options;
  const std::vector<lvo_correspondence_2d> matches{
      {u_of(10), v_of(5), u_of(11), v_of(6), 1.0f},    // lifted
      {u_of(10), -1.0f, u_of(11), v_of(6), 1.0f},      // prev outside the image
      {u_of(12), v_of(5), u_of(50), v_of(8), 1.0f},    // cur has no return
      {u_of(19), v_of(5), u_of(50), v_of(8), 1.0f},    // prev at a depth edge (counted first)
      {u_of(30), v_of(3), u_of(23), v_of(3), 1.0f},    // lifted (cur on the object)
      {u_of(30), v_of(3), u_of(23), 20.0f, 1.0f},      // cur outside the image
  };
  std::vector<lvo_correspondence_3d> out;
  lvo::LiftStats stats;
  lvo::lift_correspondences(prev, cur, matches.data(), matches.size(), options, out, &stats);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(stats.input, 6u);
  EXPECT_EQ(stats.lifted, 2u);
  EXPECT_EQ(stats.outside_image, 2u);
  EXPECT_EQ(stats.invalid, 1u);
  EXPECT_EQ(stats.discontinuity, 1u);
  EXPECT_EQ(stats.out_of_range, 0u);

  const Eigen::Vector3d p_prev_0 = scan_xyz(prev, 5, 10), p_cur_0 = scan_xyz(cur, 6, 11);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(out[0].p_prev[k], p_prev_0[k]);
    EXPECT_EQ(out[0].p_cur[k], p_cur_0[k]);
  }
  EXPECT_DOUBLE_EQ(out[0].weight, lvo::lift_weight(prev.range_m[5 * L::kWidth + 10], cur.range_m[6 * L::kWidth + 11], options));
  EXPECT_GT(out[1].weight, out[0].weight);  // the object is nearer than the cylinder
  EXPECT_LT(out[0].weight, 1.0);

  // Same call again: cleared, not appended, and no reallocation.
  const lvo_correspondence_3d* data_before = out.data();
  const std::size_t capacity_before = out.capacity();
  lvo::lift_correspondences(prev, cur, matches.data(), matches.size(), options, out, &stats);
  EXPECT_EQ(out.size(), 2u);
  EXPECT_EQ(out.data(), data_before);
  EXPECT_EQ(out.capacity(), capacity_before);

  lvo::lift_correspondences(prev, cur, nullptr, 0, options, out, &stats);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(stats.input, 0u);
}

TEST(Lift, InconsistentScanIsRefused) {
  lvo::LidarScan scan = lvo::test::make_synthetic_scan();
  scan.xyz_m.pop_back();
  EXPECT_THROW(lvo::lift_pixel(scan, 1.5f, 1.5f, LiftOptions{}), std::invalid_argument);
  std::vector<lvo_correspondence_3d> out;
  const lvo::LidarScan good = lvo::test::make_synthetic_scan();
  EXPECT_THROW(lvo::lift_correspondences(good, scan, nullptr, 0, LiftOptions{}, out), std::invalid_argument);
}

}  // namespace
