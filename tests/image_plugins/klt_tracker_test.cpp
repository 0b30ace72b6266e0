// The klt frontend (as its plugin builds it, default parameters) on synthetic sequences with
// known motion: sub-pixel accuracy, tracking across the seam, tracks living across frames,
// dropping at invalid pixels, re-detection, restart on a sequence break, prepare() ahead (also
// from another thread) and keyframes.
#include <gtest/gtest.h>

#include <set>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "corner_selection.hpp"
#include "default_params.hpp"
#include "identical_matches.hpp"
#include "frontend_params.hpp"
#include "synthetic_scene.hpp"

namespace {

using lvo::test::expect_identical;

using namespace lvo::image;
using lvo::test::DefaultParams;
using lvo::test::make_frame;
using lvo::test::SyntheticScene;

class KltTrackerTest : public ::testing::Test {
 protected:
  KltTracker make(std::map<std::string, double> overrides = {}) const {
    DefaultParams p(klt_param_specs(), std::move(overrides));
    return make_klt_tracker(p.params());
  }
  SyntheticScene scene_{{1024, 128, 5.0, 21}};

  /// Frames moving 1.5 px right and 0.2 px down per frame, ids 10, 11, ...
  std::vector<FrameImage> walk(int n) const {
    std::vector<FrameImage> frames;
    for (int i = 0; i < n; ++i)
      frames.push_back(make_frame(static_cast<uint64_t>(10 + i), scene_.render(1.5 * i, 0.2 * i, 1.0, static_cast<uint64_t>(i))));
    return frames;
  }
};


TEST_F(KltTrackerTest, SubPixelShiftIsMeasuredToATenthOfAPixel) {
  KltTracker klt = make();
  const auto& matches = klt.match(make_frame(1, scene_.render(0, 0, 1.0, 1)), make_frame(2, scene_.render(0.4, 0.3, 1.0, 2)));
  const auto stats = lvo::test::displacement_stats(matches, 0.4, 0.3, 0.3, 1024);
  EXPECT_GE(stats.total, 300u);
  EXPECT_GT(stats.fraction(), 0.9) << stats.within << " / " << stats.total;
  EXPECT_GT(lvo::test::displacement_stats(matches, 0.4, 0.3, 0.1, 1024).fraction(), 0.8);
}

TEST_F(KltTrackerTest, TracksAcrossTheSeam) {
  KltTracker klt = make();
  const double k = 9.0;
  const auto& matches = klt.match(make_frame(1, scene_.render(0, 0, 1.0, 1)), make_frame(2, scene_.render(k, 0, 1.0, 2)));
  const auto stats = lvo::test::displacement_stats(matches, k, 0.0, 0.3, 1024);
  EXPECT_GE(stats.total, 300u);
  EXPECT_GT(stats.fraction(), 0.9) << stats.within << " / " << stats.total;
  EXPECT_GE(stats.across_seam, 3u) << "tracks moving from the last columns to the first must survive";
  for (const PixelMatch& m : matches) {
    EXPECT_GE(m.cur.x, -0.5f);
    EXPECT_LT(m.cur.x, 1023.5f);
  }
}

TEST_F(KltTrackerTest, TracksLiveAcrossManyFramesWithoutRedetection) {
  KltTracker klt = make();
  const double du = 2.5, dv = 0.2;
  std::vector<FrameImage> frames;
  for (int i = 0; i < 5; ++i)
    frames.push_back(make_frame(static_cast<uint64_t>(10 + i), scene_.render(du * i, dv * i, 1.0, static_cast<uint64_t>(i))));
  klt.match(frames[0], frames[1]);
  std::set<uint64_t> first_ids;
  for (const Track& t : klt.tracks()) first_ids.insert(t.id);
  const size_t detections_after_first = klt.detections_run();
  for (size_t i = 2; i < frames.size(); ++i) {
    const auto& matches = klt.match(frames[i - 1], frames[i]);
    const auto stats = lvo::test::displacement_stats(matches, du, dv, 0.3, 1024);
    EXPECT_GT(stats.fraction(), 0.9) << "step " << i;
    EXPECT_GE(static_cast<double>(matches.size()), 0.9 * static_cast<double>(klt.num_features_prev())) << "step " << i;
    EXPECT_GE(klt.tracks().size(), 500u) << "step " << i;  // never below min_tracks: no re-detection needed
  }
  size_t old_tracks = 0;
  for (const Track& t : klt.tracks()) {
    if (t.age >= 4 && first_ids.count(t.id)) ++old_tracks;
  }
  EXPECT_GE(old_tracks, 300u) << "tracks born in the first frame must still be followed four frames later";
  EXPECT_EQ(klt.detections_run(), detections_after_first);
}

TEST_F(KltTrackerTest, DropsTracksOnInvalidPixelsAndRedetectsWhenTooFewRemain) {
  KltTracker klt = make({{"min_tracks", 400}, {"max_tracks", 800}});
  const auto f1 = make_frame(1, scene_.render(0, 0, 1.0, 1));
  klt.match(f1, make_frame(2, scene_.render(1, 0, 1.0, 2)));
  const size_t detections = klt.detections_run();
  ASSERT_GE(klt.tracks().size(), 400u);
  // Frame 3: most of the image is invalid; tracks there must end.
  FrameImage f3 = make_frame(3, scene_.render(2, 0, 1.0, 3));
  f3.mask = f3.mask.clone();
  f3.mask.colRange(100, 1024).setTo(0);
  const auto& matches = klt.match(make_frame(2, scene_.render(1, 0, 1.0, 2)), f3);
  for (const PixelMatch& m : matches) EXPECT_LT(m.cur.x, 100.0f);
  EXPECT_GT(klt.detections_run(), detections) << "fewer than min_tracks left: new corners expected";
  for (const Track& t : klt.tracks()) EXPECT_LT(t.pt.x, 100.0f) << "new corners only on usable pixels";
}

TEST_F(KltTrackerTest, ASequenceBreakStartsAfresh) {
  KltTracker klt = make();
  klt.match(make_frame(1, scene_.render(0, 0)), make_frame(2, scene_.render(1, 0)));
  const size_t detections = klt.detections_run();
  // prev is not the frame the tracks were left in (id 2): start again on prev.
  const auto& matches = klt.match(make_frame(7, scene_.render(5, 0)), make_frame(8, scene_.render(6, 0)));
  EXPECT_EQ(klt.detections_run(), detections + 1);
  EXPECT_GT(lvo::test::displacement_stats(matches, 1.0, 0.0, 0.3, 1024).fraction(), 0.9);
  for (const Track& t : klt.tracks()) EXPECT_LE(t.age, 1);
  klt.reset();
  EXPECT_TRUE(klt.tracks().empty());
  EXPECT_EQ(klt.detections_run(), 0u);
}

TEST_F(KltTrackerTest, TracksKeepTheirDistanceAlsoAcrossTheSeam) {
  KltTracker klt = make();
  klt.match(make_frame(1, scene_.render(0, 0, 1.0, 1)), make_frame(2, scene_.render(1, 0, 1.0, 2)));
  const auto& tracks = klt.tracks();
  ASSERT_GE(tracks.size(), 300u);
  size_t seam_pairs_checked = 0;
  for (size_t a = 0; a < tracks.size(); ++a)
    for (size_t b = a + 1; b < tracks.size(); ++b) {
      const double dx = circular_dx(tracks[a].pt.x, tracks[b].pt.x, 1024), dy = tracks[b].pt.y - tracks[a].pt.y;
      if (std::abs(tracks[b].pt.x - tracks[a].pt.x) > 512) ++seam_pairs_checked;
      // Corners start min_distance_px (8) apart and this motion is a pure translation.
      ASSERT_GE(std::hypot(dx, dy), 8.0 - 0.1) << tracks[a].pt << " " << tracks[b].pt;
    }
  EXPECT_GT(seam_pairs_checked, 0u);
}

TEST_F(KltTrackerTest, ForwardBackwardCheckRejectsAnUnrelatedImage) {
  KltTracker klt = make();
  SyntheticScene other({1024, 128, 5.0, 99});
  const auto& matches = klt.match(make_frame(1, scene_.render(0, 0)), make_frame(2, other.render(0, 0)));
  EXPECT_LT(static_cast<double>(matches.size()), 0.1 * static_cast<double>(klt.num_features_prev()));
}

TEST_F(KltTrackerTest, PrepareAheadGivesTheSameMatches) {
  const std::vector<FrameImage> frames = walk(6);
  KltTracker plain = make({{"min_tracks", 900}}), prepared = make({{"min_tracks", 900}});  // top-ups too
  prepared.prepare(frames[0]);
  for (size_t i = 1; i < frames.size(); ++i) {
    prepared.prepare(frames[i]);
    const std::vector<PixelMatch> expected = plain.match(frames[i - 1], frames[i]);
    ASSERT_GE(expected.size(), 300u);
    expect_identical(prepared.match(frames[i - 1], frames[i]), expected, "step " + std::to_string(i));
    EXPECT_EQ(prepared.tracks().size(), plain.tracks().size());
    EXPECT_EQ(prepared.detections_run(), plain.detections_run());
  }
  EXPECT_GT(plain.detections_run(), 1u) << "the sequence should exercise top-ups";
}

// Pipelined, prepare() also computes the corner response the top-ups (forced here) use.
TEST_F(KltTrackerTest, PrepareOnAnotherThreadDuringMatchGivesTheSameMatches) {
  const std::vector<FrameImage> frames = walk(6);
  KltTracker plain = make({{"min_tracks", 900}}), pipelined = make({{"min_tracks", 900}});
  pipelined.prepare(frames[0]);
  pipelined.prepare(frames[1]);
  for (size_t i = 1; i < frames.size(); ++i) {
    std::thread ahead;
    if (i + 1 < frames.size()) ahead = std::thread([&] { pipelined.prepare(frames[i + 1]); });
    const std::vector<PixelMatch> got = pipelined.match(frames[i - 1], frames[i]);
    if (ahead.joinable()) ahead.join();
    expect_identical(got, plain.match(frames[i - 1], frames[i]), "step " + std::to_string(i));
    EXPECT_EQ(pipelined.tracks().size(), plain.tracks().size());
    for (size_t t = 0; t < plain.tracks().size(); ++t) ASSERT_EQ(pipelined.tracks()[t].pt, plain.tracks()[t].pt);
  }
  EXPECT_GT(plain.detections_run(), 2u) << "the sequence should exercise top-ups";
  EXPECT_EQ(pipelined.detections_run(), plain.detections_run());
}

TEST_F(KltTrackerTest, AKeyframesTracksAreFollowedIntoEachNewFrame) {
  const std::vector<FrameImage> frames = walk(5);
  KltTracker keyframed = make();
  std::set<std::pair<float, float>> keyframe_corners;
  for (size_t i = 1; i < frames.size(); ++i) {
    KltTracker fresh = make();  // detects on K and tracks K -> frame i in one call
    const std::vector<PixelMatch>& matches = keyframed.match(frames[0], frames[i]);
    expect_identical(matches, fresh.match(frames[0], frames[i]), "K -> frame " + std::to_string(i));
    const auto stats = lvo::test::displacement_stats(matches, 1.5 * i, 0.2 * i, 0.3, 1024);
    EXPECT_GT(stats.fraction(), 0.9) << "K -> frame " << i;
    EXPECT_GE(stats.total, 300u);
    for (const PixelMatch& m : matches) {
      if (i == 1) keyframe_corners.insert({m.prev.x, m.prev.y});
      else EXPECT_TRUE(keyframe_corners.count({m.prev.x, m.prev.y})) << "prev points are K's corners, " << m.prev;
    }
  }
  EXPECT_EQ(keyframed.detections_run(), 1u) << "K's corners are detected once";
  // A new keyframe, the last cur: its tracks continue (ages grow), no detection.
  const FrameImage next = make_frame(20, scene_.render(1.5 * 5, 0.2 * 5, 1.0, 5));
  const auto stats = lvo::test::displacement_stats(keyframed.match(frames[4], next), 1.5, 0.2, 0.3, 1024);
  EXPECT_GT(stats.fraction(), 0.9);
  EXPECT_EQ(keyframed.detections_run(), 1u);
  for (const Track& t : keyframed.tracks()) EXPECT_EQ(t.age, 2) << "born in K, followed into frame 4, then into next";
}

TEST_F(KltTrackerTest, PrevNeedNotBeTheLastCur) {
  const std::vector<FrameImage> frames = walk(5);
  KltTracker klt = make();
  klt.match(frames[0], frames[1]);
  klt.match(frames[1], frames[2]);
  klt.match(frames[2], frames[3]);
  const size_t detections = klt.detections_run();
  // frames[1] is neither the reference (frames[2]) nor the last cur (frames[3]): start on it.
  KltTracker fresh = make();
  const std::vector<PixelMatch> matches = klt.match(frames[1], frames[4]);
  expect_identical(matches, fresh.match(frames[1], frames[4]), "older prev");
  EXPECT_EQ(klt.detections_run(), detections + 1);
  EXPECT_GT(lvo::test::displacement_stats(matches, 4.5, 0.6, 0.3, 1024).fraction(), 0.9);
}

// KLT's top-up selects corners from a response computed ahead; it must pick exactly what
// cv::goodFeaturesToTrack picks, on textured, noisy and tie-heavy (repeated pattern) images,
// with masks full of holes, with and without a corner budget and a minimum distance.
TEST(CornerSelection, PicksExactlyWhatGoodFeaturesToTrackPicks) {
  SyntheticScene scene({1242, 128, 5.0, 3});
  cv::Mat checker(128, 1242, CV_8UC1);
  for (int y = 0; y < checker.rows; ++y)
    for (int x = 0; x < checker.cols; ++x) checker.at<uint8_t>(y, x) = ((x / 8 + y / 8) % 2) ? 200 : 40;
  cv::Mat noise(128, 1242, CV_8UC1);
  cv::randu(noise, 0, 256);
  size_t compared = 0;
  for (const cv::Mat& image : {scene.render(0, 0, 1.0, 1), checker, noise}) {
    cv::Mat holes(image.size(), CV_8UC1);
    cv::randu(holes, 0, 10);
    const cv::Mat mask = holes > 1;  // about 20 % of the pixels off
    for (const cv::Mat& m : {cv::Mat(), mask})
      for (int max_corners : {0, 300, 4000})
        for (double min_distance : {0.0, 1.0, 8.0}) {
          std::vector<cv::Point2f> expected, got;
          std::vector<float> expected_q, got_q;
          cv::goodFeaturesToTrack(image, expected, max_corners, 0.01, min_distance, m, expected_q, 3, 3, false, 0.04);
          for (bool ahead : {false, true}) {  // on demand, and sorted ahead as prepare() does
            select_corners(corner_response(image, ahead), m, max_corners, 0.01, min_distance, got, got_q);
            ASSERT_EQ(got.size(), expected.size()) << max_corners << " " << min_distance << " " << ahead;
            for (size_t i = 0; i < got.size(); ++i) {
              ASSERT_EQ(got[i], expected[i]) << "corner " << i << " " << ahead;
              ASSERT_EQ(got_q[i], expected_q[i]) << "corner " << i << " " << ahead;
            }
            compared += got.size();
          }
        }
  }
  EXPECT_GT(compared, 20000u);
}

}  // namespace
