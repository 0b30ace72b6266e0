// Speed features of the frontends (issue 7) must not change what they find: the motion
// prediction is geometrically right, windowed matching finds the motion brute force finds (and
// falls back when the prediction is wrong), KLT follows a large motion from a prediction with
// fewer pyramid levels, detect_ms reaches the ABI, and the one-sort bucketing keeps the order.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <string>

#include <Eigen/Geometry>

#include "default_params.hpp"
#include "frontend_params.hpp"
#include "grid_bucketing.hpp"
#include "lvo/pipeline/pipeline.hpp"
#include "motion_prediction.hpp"
#include "support/synthetic_scan.hpp"
#include "synthetic_scene.hpp"

namespace {

using namespace lvo::image;
using lvo::test::DefaultParams;
using lvo::test::make_frame;
using lvo::test::SyntheticScene;

lvo_motion_hint hint_of(const Eigen::Matrix4d& T_prev_cur) {
  lvo_motion_hint h{};
  h.struct_size = sizeof(h);
  h.has_prediction = 1;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) h.T_prev_cur[4 * r + c] = T_prev_cur(r, c);
  return h;
}

Eigen::Matrix4d yaw_by_columns(double k, int width) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = Eigen::AngleAxisd(2.0 * M_PI * k / width, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

// A frame view of `width` x `height` with no image data: MotionPrediction reads sizes and the scan.
lvo_frame_view frame_view(int width, int height, const lvo_scan_view* scan) {
  lvo_frame_view f{};
  f.struct_size = sizeof(f);
  f.image = lvo_image_view{sizeof(lvo_image_view), width, height, width, LVO_PIXEL_U8, nullptr};
  f.scan = scan;
  return f;
}

TEST(MotionPrediction, WithoutAHintNothingIsPredicted) {
  const lvo_frame_view f = frame_view(1024, 128, nullptr);
  const MotionPrediction p(f, nullptr);
  EXPECT_FALSE(p.available());
  EXPECT_FALSE(p.predict({10, 10}).has_value());
  EXPECT_EQ(p.predict_or_shift({10, 10}), cv::Point2f(10, 10));
  lvo_motion_hint none{};
  none.struct_size = sizeof(none);
  EXPECT_FALSE(MotionPrediction(f, &none).available());
}

TEST(MotionPrediction, APureYawIsAColumnShiftEvenWithoutXyz) {
  const lvo_frame_view f = frame_view(1024, 128, nullptr);
  const lvo_motion_hint h = hint_of(yaw_by_columns(12.0, 1024));
  const MotionPrediction p(f, &h);
  ASSERT_TRUE(p.available());
  const cv::Point2f q = p.predict_or_shift({100, 40});
  EXPECT_NEAR(q.x, 112.0, 1e-3);
  EXPECT_NEAR(q.y, 40.0, 1e-6);
}

TEST(MotionPrediction, PredictsWhereAPointOfTheRoomAppearsAfterAYawAndAStepForward) {
  lvo::test::SyntheticScanOptions o;
  const lvo::LidarScan prev = lvo::test::make_room_scan(o);
  const lvo_scan_view view = lvo::make_scan_view(prev);
  // p_prev = T_prev_cur p_cur: the sensor moved 0.4 m along x and turned 3 degrees.
  Eigen::Matrix4d T = yaw_by_columns(1024.0 * 3.0 / 360.0, o.width);
  T(0, 3) = 0.4;
  const lvo_motion_hint h = hint_of(T);
  const MotionPrediction p(frame_view(o.width, o.height, &view), &h);
  const Eigen::Matrix4d T_cur_prev = T.inverse();
  const double fov = o.vertical_fov_deg * M_PI / 180.0;
  int checked = 0;
  for (int u = 4; u < o.height - 4; u += 5)
    for (int v = 0; v < o.width; v += 37) {
      const size_t i = static_cast<size_t>(u) * o.width + v;
      if (!prev.valid[i]) continue;
      const Eigen::Vector3d q = (T_cur_prev * Eigen::Vector4d(prev.xyz_m[3 * i], prev.xyz_m[3 * i + 1], prev.xyz_m[3 * i + 2], 1)).head<3>();
      // The room scan's own projection (synthetic_scan.hpp): column centre v looks at azimuth
      // 2 pi (1 - (v + 0.5) / W), row centre u at elevation (0.5 - (u + 0.5) / H) fov.
      double az = std::atan2(q.y(), q.x());
      if (az < 0) az += 2 * M_PI;
      double x_true = o.width * (1.0 - az / (2 * M_PI)) - 0.5;
      const double y_true = (0.5 - std::atan2(q.z(), q.head<2>().norm()) / fov) * o.height - 0.5;
      const auto pred = p.predict({static_cast<float>(v), static_cast<float>(u)});
      ASSERT_TRUE(pred.has_value());
      const double dx = std::remainder(pred->x - x_true, o.width);
      EXPECT_NEAR(dx, 0.0, 0.05) << "u " << u << " v " << v;
      EXPECT_NEAR(pred->y, y_true, 0.05) << "u " << u << " v " << v;
      ++checked;
    }
  EXPECT_GT(checked, 200);
}

class WindowedMatching : public ::testing::TestWithParam<bool> {  // param: orb (true) or brisk
 protected:
  DescriptorFrontend make(std::map<std::string, double> overrides = {}) const {
    if (GetParam()) {
      DefaultParams p(orb_param_specs(), std::move(overrides));
      return make_orb_frontend(p.params());
    }
    DefaultParams p(brisk_param_specs(), std::move(overrides));
    return make_brisk_frontend(p.params());
  }
  SyntheticScene scene_{{1024, 128, 5.0, 11}};
};

TEST_P(WindowedMatching, FindsTheMotionAtLeastAsWellAsAllPairs) {
  const double k = 37.0;
  const FrameImage a = make_frame(1, scene_.render(0, 0, 1.0, 1)), b = make_frame(2, scene_.render(k, 0, 1.0, 2));
  DescriptorFrontend all_pairs = make({{"search_radius_px", 0.0}});
  const auto brute = lvo::test::displacement_stats(all_pairs.match(a, b), k, 0, 1.0, 1024);
  DescriptorFrontend windowed = make();
  const lvo_frame_view f = frame_view(1024, 128, nullptr);
  const lvo_motion_hint h = hint_of(yaw_by_columns(k + 3.0, 1024));  // a prediction 3 px off
  const auto win = lvo::test::displacement_stats(windowed.match(a, b, MotionPrediction(f, &h)), k, 0, 1.0, 1024);
  EXPECT_GE(win.within, brute.within * 95 / 100) << win.within << " vs " << brute.within;
  EXPECT_GT(win.fraction(), 0.9);
  EXPECT_GE(win.across_seam, 5u);
  EXPECT_GT(windowed.detect_ms(), 0.0);
}

TEST_P(WindowedMatching, AWrongPredictionFallsBackToAllPairs) {
  const double k = 37.0;
  const FrameImage a = make_frame(1, scene_.render(0, 0, 1.0, 1)), b = make_frame(2, scene_.render(k, 0, 1.0, 2));
  DescriptorFrontend all_pairs = make({{"search_radius_px", 0.0}});
  const std::vector<PixelMatch> brute = all_pairs.match(a, b);
  DescriptorFrontend windowed = make();
  const lvo_frame_view f = frame_view(1024, 128, nullptr);
  const lvo_motion_hint h = hint_of(yaw_by_columns(k + 300.0, 1024));  // nothing near the windows
  const std::vector<PixelMatch> got = windowed.match(a, b, MotionPrediction(f, &h));
  ASSERT_EQ(got.size(), brute.size());
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].prev, brute[i].prev);
    EXPECT_EQ(got[i].cur, brute[i].cur);
  }
}

INSTANTIATE_TEST_SUITE_P(Frontends, WindowedMatching, ::testing::Values(true, false),
                         [](const auto& info) { return info.param ? "orb" : "brisk"; });

/// KLT (parameter overrides `numbers`) between two synthetic frames shift_px columns (yaw)
/// apart, the host predicting predicted_px: how many tracks moved by the true shift.
struct KltRun {
  lvo::test::DisplacementStats stats;
  std::size_t full_pyramid_retries = 0;
  double detect_ms = 0.0;
};
KltRun track_predicted_yaw(const std::map<std::string, double>& numbers, double shift_px, double predicted_px) {
  SyntheticScene scene({1024, 128, 5.0, 3});
  DefaultParams params(klt_param_specs(), numbers);
  KltTracker tracker = make_klt_tracker(params.params());
  const FrameImage a = make_frame(1, scene.render(0, 0, 1.0, 1)), b = make_frame(2, scene.render(shift_px, 0, 1.0, 2));
  const lvo_frame_view f = frame_view(1024, 128, nullptr);
  const lvo_motion_hint h = hint_of(yaw_by_columns(predicted_px, 1024));
  KltRun run;
  run.stats = lvo::test::displacement_stats(tracker.match(a, b, MotionPrediction(f, &h)), shift_px, 0, 0.5, 1024);
  run.full_pyramid_retries = tracker.full_pyramid_retries();
  run.detect_ms = tracker.detect_ms();
  return run;
}

TEST(KltPrediction, FollowsALargeMotionFromThePredictionWithoutTheCoarseLevels) {
  const double k = 60.0;  // beyond what 1 level (+-20 px) follows from zero motion
  const KltRun run = track_predicted_yaw({{"predicted_pyramid_levels", 1.0}}, k, k - 2.0);
  EXPECT_GE(run.stats.total, 200u);
  EXPECT_GT(run.stats.fraction(), 0.95) << run.stats.within << " / " << run.stats.total;
  EXPECT_GT(run.detect_ms, 0.0);
}

TEST(KltPrediction, AFarOffPredictionFallsBackToTheWholePyramid) {
  // predicted_pyramid_levels 0: LK follows ~10 px from the start
  const double k = 30.0;
  const KltRun run = track_predicted_yaw({}, k, k - 22.0);  // 22 px short
  EXPECT_EQ(run.full_pyramid_retries, 1u);
  EXPECT_GE(run.stats.total, 200u);
  EXPECT_GT(run.stats.fraction(), 0.95) << run.stats.within << " / " << run.stats.total;
}

// configs/default.yaml (and klt_ambient_p2plane.yaml) run KLT with these settings: 400 tracks,
// a 15 px window, 10 iterations, LK from the prediction on the full-resolution level only
// (predicted_pyramid_levels 0, the parameter's default). A hand-held step's prediction is a few
// pixels off: that must be followed without the pyramid, and a far-off one must still be
// recovered by the whole-pyramid retry.
std::map<std::string, double> default_yaml_klt() {
  return {{"max_tracks", 400.0}, {"min_tracks", 200.0}, {"win_size_px", 15.0}, {"max_iterations", 10.0}};
}

TEST(KltPrediction, TheDefaultYamlSettingsFollowAPredictionAFewPixelsOffAtFullResolution) {
  const double k = 30.0;
  const KltRun run = track_predicted_yaw(default_yaml_klt(), k, k - 3.0);  // 3 px short
  EXPECT_EQ(run.full_pyramid_retries, 0u);
  EXPECT_GE(run.stats.total, 300u);
  EXPECT_GT(run.stats.fraction(), 0.95) << run.stats.within << " / " << run.stats.total;
}

TEST(KltPrediction, TheDefaultYamlSettingsRecoverAFarOffPredictionWithTheWholePyramid) {
  const double k = 30.0;
  const KltRun run = track_predicted_yaw(default_yaml_klt(), k, k - 22.0);  // 22 px short: beyond a 15 px window
  EXPECT_EQ(run.full_pyramid_retries, 1u);
  EXPECT_GE(run.stats.total, 300u);
  EXPECT_GT(run.stats.fraction(), 0.95) << run.stats.within << " / " << run.stats.total;
}

TEST(CorrespondenceBuffer, PublishesDetectAndMatchMilliseconds) {
  CorrespondenceBuffer buffer;
  lvo_correspondences_2d_out out{};
  out.struct_size = sizeof(out);
  buffer.publish({{{1, 2}, {3, 4}, 1.0f}}, 1024, 10, 20, out, 2.5, 0.75);
  EXPECT_DOUBLE_EQ(out.detect_ms, 2.5);
  EXPECT_DOUBLE_EQ(out.match_ms, 0.75);
  lvo_correspondences_2d_out old{};
  old.struct_size = offsetof(lvo_correspondences_2d_out, detect_ms);  // a host from before the field
  old.detect_ms = -1;
  buffer.publish({}, 1024, 10, 20, old, 2.5, 0.75);
  EXPECT_EQ(old.detect_ms, -1) << "written beyond the host's struct_size";
}

// The order the round-robin documentation defines, computed the direct way (two sorts).
std::vector<int> reference_bucket_select(const std::vector<cv::Point2f>& pts, const std::vector<float>& resp,
                                         cv::Size size, int cell_px, int max_count) {
  const int cols = std::max(1, (size.width + cell_px - 1) / cell_px), rows = std::max(1, (size.height + cell_px - 1) / cell_px);
  const size_t n = pts.size();
  std::vector<int> cell(n), rank(n);
  for (size_t i = 0; i < n; ++i) {
    const int cx = std::clamp(static_cast<int>(std::floor((pts[i].x + 0.5f) / cell_px)), 0, cols - 1);
    const int cy = std::clamp(static_cast<int>(std::floor((pts[i].y + 0.5f) / cell_px)), 0, rows - 1);
    cell[i] = cy * cols + cx;
  }
  auto stronger = [&](size_t a, size_t b) { return resp[a] != resp[b] ? resp[a] > resp[b] : a < b; };
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return cell[a] != cell[b] ? cell[a] < cell[b] : stronger(a, b); });
  for (size_t k = 0; k < n; ++k) rank[order[k]] = (k > 0 && cell[order[k]] == cell[order[k - 1]]) ? rank[order[k - 1]] + 1 : 0;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return rank[a] != rank[b] ? rank[a] < rank[b] : stronger(a, b); });
  std::vector<int> out;
  for (size_t k = 0; k < std::min(n, static_cast<size_t>(max_count)); ++k) out.push_back(static_cast<int>(order[k]));
  return out;
}

TEST(GridBucketing, OneSortGivesTheRoundRobinOrderIncludingTies) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> x(-0.5f, 1023.4f), y(-0.5f, 127.4f);
  std::uniform_int_distribution<int> coarse(0, 20);  // few distinct responses: many ties
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<cv::Point2f> pts;
    std::vector<float> resp;
    for (int i = 0; i < 3000; ++i) {
      pts.push_back({x(rng), y(rng)});
      resp.push_back(static_cast<float>(coarse(rng)));
    }
    for (int max_count : {1, 100, 1000, 5000})
      EXPECT_EQ(bucket_select(pts, resp, {1024, 128}, 32, max_count),
                reference_bucket_select(pts, resp, {1024, 128}, 32, max_count));
  }
}

}  // namespace
