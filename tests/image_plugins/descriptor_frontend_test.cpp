// The orb and brisk frontends (as their plugins build them, default parameters) on synthetic
// image pairs with known motion: circular shifts across the seam, sub-pixel shifts, masks,
// caching by frame id, prepare() ahead (also from another thread) and keyframes.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <thread>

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

struct Flavour {
  const char* name;
  std::function<std::vector<lvo::sdk::ParamSpec>()> specs;
  std::function<DescriptorFrontend(const lvo::sdk::Params&)> make;
};

void PrintTo(const Flavour& f, std::ostream* os) { *os << f.name; }

class DescriptorFrontendTest : public ::testing::TestWithParam<Flavour> {
 protected:
  DescriptorFrontend make(std::map<std::string, double> overrides = {}) const {
    DefaultParams p(GetParam().specs(), std::move(overrides));
    return GetParam().make(p.params());
  }
  SyntheticScene scene_{{1024, 128, 5.0, 11}};

  /// Frames moving 2.5 px right and 0.2 px down per frame, ids 10, 11, ...
  std::vector<FrameImage> walk(int n) const {
    std::vector<FrameImage> frames;
    for (int i = 0; i < n; ++i)
      frames.push_back(make_frame(static_cast<uint64_t>(10 + i), scene_.render(2.5 * i, 0.2 * i, 1.0, static_cast<uint64_t>(i))));
    return frames;
  }
};


TEST_P(DescriptorFrontendTest, CircularShiftAcrossTheSeam) {
  DescriptorFrontend frontend = make();
  const double k = 37.0;
  const auto& matches = frontend.match(make_frame(1, scene_.render(0, 0, 1.0, 1)), make_frame(2, scene_.render(k, 0, 1.0, 2)));
  const auto stats = lvo::test::displacement_stats(matches, k, 0.0, 1.0, 1024);
  EXPECT_GE(stats.total, 200u);
  EXPECT_GT(stats.fraction(), 0.9) << stats.within << " / " << stats.total;
  EXPECT_GE(stats.across_seam, 5u) << "features that moved across column 0 must still be matched";
  // Features right at the seam (within 5 columns of it) are found: the wrap band works.
  size_t at_seam = 0;
  for (const PixelMatch& m : matches) at_seam += (m.prev.x < 5.0f || m.prev.x > 1018.0f) ? 1 : 0;
  EXPECT_GE(at_seam, 1u);
}

TEST_P(DescriptorFrontendTest, SubPixelShift) {
  DescriptorFrontend frontend = make();
  const auto& matches = frontend.match(make_frame(1, scene_.render(0, 0, 1.0, 1)),
                                       make_frame(2, scene_.render(0.4, 0.3, 1.0, 2)));
  const auto stats = lvo::test::displacement_stats(matches, 0.4, 0.3, 1.0, 1024);
  EXPECT_GE(stats.total, 200u);
  EXPECT_GT(stats.fraction(), 0.9) << stats.within << " / " << stats.total;
}

TEST_P(DescriptorFrontendTest, FeaturesReachTheTopAndBottomBeamsAndSpreadOverTheImage) {
  DescriptorFrontend frontend = make();
  const FeatureSet f = frontend.detect_and_describe(make_frame(1, scene_.render(0, 0)));
  ASSERT_GE(f.keypoints.size(), 200u);
  EXPECT_EQ(f.descriptors.rows, static_cast<int>(f.keypoints.size()));
  size_t top = 0, bottom = 0;
  cv::Mat cells = cv::Mat::zeros(2, 8, CV_8UC1);  // 128 x 64 px cells
  for (const cv::KeyPoint& k : f.keypoints) {
    top += k.pt.y < 8 ? 1 : 0;
    bottom += k.pt.y > 119 ? 1 : 0;
    cells.at<uint8_t>(std::min(1, static_cast<int>(k.pt.y) / 64), std::min(7, static_cast<int>(k.pt.x) / 128)) = 1;
  }
  EXPECT_GE(top, 5u);
  EXPECT_GE(bottom, 5u);
  EXPECT_EQ(cv::countNonZero(cells), 16);
}

TEST_P(DescriptorFrontendTest, NeverPicksInvalidPixels) {
  DescriptorFrontend frontend = make();
  lvo::image::FrameImage prev = make_frame(1, scene_.render(0, 0, 1.0, 1));
  lvo::image::FrameImage cur = make_frame(2, scene_.render(3, 0, 1.0, 2));
  lvo::test::add_dropouts(prev, 0.02, 5);
  lvo::test::add_dropouts(cur, 0.02, 6);
  prev.mask.colRange(300, 500).setTo(0);
  const auto& matches = frontend.match(prev, cur);
  ASSERT_FALSE(matches.empty());
  for (const PixelMatch& m : matches) {
    ASSERT_NE(prev.mask.at<uint8_t>(cvRound(m.prev.y), cvRound(m.prev.x)), 0) << m.prev;
    ASSERT_NE(cur.mask.at<uint8_t>(cvRound(m.cur.y), cvRound(m.cur.x)), 0) << m.cur;
  }
  const auto stats = lvo::test::displacement_stats(matches, 3.0, 0.0, 1.0, 1024);
  EXPECT_GT(stats.fraction(), 0.9);
}

TEST_P(DescriptorFrontendTest, DetectsEachFrameOnceInASequenceAndResetForgets) {
  DescriptorFrontend frontend = make();
  const auto f1 = make_frame(1, scene_.render(0, 0, 1.0, 1));
  const auto f2 = make_frame(2, scene_.render(2, 0, 1.0, 2));
  const auto f3 = make_frame(3, scene_.render(4, 0, 1.0, 3));
  frontend.match(f1, f2);
  EXPECT_EQ(frontend.frames_detected(), 2u);
  const size_t n2 = frontend.num_features_cur();
  frontend.match(f2, f3);  // f2 is the cached cur of the last call
  EXPECT_EQ(frontend.frames_detected(), 3u);
  EXPECT_EQ(frontend.num_features_prev(), n2);
  const auto stats = lvo::test::displacement_stats(frontend.match(f3, f3), 0.0, 0.0, 0.01, 1024);
  EXPECT_EQ(frontend.frames_detected(), 3u);  // same id twice: one detection, served from cache
  EXPECT_GT(stats.fraction(), 0.99);
  frontend.reset();
  frontend.match(f2, f3);
  EXPECT_EQ(frontend.frames_detected(), 2u);
}

TEST_P(DescriptorFrontendTest, PrepareAheadGivesTheSameMatchesAndDetectsEachFrameOnce) {
  const std::vector<FrameImage> frames = walk(6);
  DescriptorFrontend plain = make(), prepared = make();
  prepared.prepare(frames[0]);
  prepared.prepare(frames[1]);
  for (size_t i = 1; i < frames.size(); ++i) {
    if (i + 1 < frames.size()) prepared.prepare(frames[i + 1]);  // one frame ahead, as the pipelined host does
    const std::vector<PixelMatch> expected = plain.match(frames[i - 1], frames[i]);
    ASSERT_GE(expected.size(), 200u);
    expect_identical(prepared.match(frames[i - 1], frames[i]), expected, "step " + std::to_string(i));
    EXPECT_EQ(prepared.num_features_prev(), plain.num_features_prev());
    EXPECT_EQ(prepared.num_features_cur(), plain.num_features_cur());
  }
  EXPECT_EQ(prepared.frames_detected(), frames.size());
  EXPECT_EQ(prepared.frames_described(), frames.size());
  EXPECT_EQ(plain.frames_detected(), frames.size());
  EXPECT_EQ(plain.frames_described(), frames.size());
}

TEST_P(DescriptorFrontendTest, PrepareOnAnotherThreadDuringMatchGivesTheSameMatches) {
  const std::vector<FrameImage> frames = walk(6);
  DescriptorFrontend plain = make(), pipelined = make();
  pipelined.prepare(frames[0]);
  pipelined.prepare(frames[1]);
  for (size_t i = 1; i < frames.size(); ++i) {
    std::thread ahead;
    if (i + 1 < frames.size()) ahead = std::thread([&] { pipelined.prepare(frames[i + 1]); });
    const std::vector<PixelMatch> got = pipelined.match(frames[i - 1], frames[i]);
    if (ahead.joinable()) ahead.join();
    expect_identical(got, plain.match(frames[i - 1], frames[i]), "step " + std::to_string(i));
  }
  EXPECT_EQ(pipelined.frames_detected(), frames.size());
}

TEST_P(DescriptorFrontendTest, PreparedFramesAreBounded) {
  const std::vector<FrameImage> frames = walk(9);
  DescriptorFrontend frontend = make();
  for (const FrameImage& f : frames) frontend.prepare(f);
  EXPECT_EQ(frontend.frames_cached(), 4u) << "at most 4 frames prepared ahead; the oldest go first";
  frontend.match(frames[0], frames[8]);  // frames[0] was evicted: detected again, correctly
  EXPECT_EQ(frontend.frames_detected(), frames.size() + 1);
  EXPECT_GT(lvo::test::displacement_stats(frontend.match(frames[7], frames[8]), 2.5, 0.2, 1.0, 1024).fraction(), 0.9);
}

TEST_P(DescriptorFrontendTest, AKeyframeIsDetectedOnceAndMatchedToEachNewFrame) {
  const std::vector<FrameImage> frames = walk(5);
  DescriptorFrontend keyframed = make();
  for (size_t i = 1; i < frames.size(); ++i) {
    keyframed.prepare(frames[i]);
    DescriptorFrontend fresh = make();
    const std::vector<PixelMatch>& matches = keyframed.match(frames[0], frames[i]);
    expect_identical(matches, fresh.match(frames[0], frames[i]), "K -> frame " + std::to_string(i));
    EXPECT_GT(lvo::test::displacement_stats(matches, 2.5 * i, 0.2 * i, 1.0, 1024).fraction(), 0.9) << i;
  }
  EXPECT_EQ(keyframed.frames_detected(), frames.size()) << "K once, each cur once";
  EXPECT_EQ(keyframed.frames_described(), frames.size()) << "K once, each cur once";
  // The last cur becomes the keyframe: no detection either.
  const FrameImage next = make_frame(20, scene_.render(2.5 * 5, 0.2 * 5, 1.0, 5));
  keyframed.prepare(next);
  keyframed.match(frames[4], next);
  EXPECT_EQ(keyframed.frames_detected(), frames.size() + 1);
  EXPECT_EQ(keyframed.frames_described(), frames.size() + 1);
}

TEST_P(DescriptorFrontendTest, PrevNeedNotBeTheLastCur) {
  const std::vector<FrameImage> frames = walk(5);
  DescriptorFrontend frontend = make();
  frontend.match(frames[0], frames[1]);
  frontend.match(frames[1], frames[2]);
  frontend.match(frames[2], frames[3]);
  // frames[1] is neither the reference (frames[2]) nor the last cur (frames[3]) any more.
  DescriptorFrontend fresh = make();
  expect_identical(frontend.match(frames[1], frames[4]), fresh.match(frames[1], frames[4]), "older prev");
  EXPECT_GT(lvo::test::displacement_stats(fresh.match(frames[1], frames[4]), 7.5, 0.6, 1.0, 1024).fraction(), 0.9);
}

TEST_P(DescriptorFrontendTest, DisplacementGateRejectsFarPairs) {
  DescriptorFrontend gated = make({{"max_displacement_px", 10.0}});
  const auto& matches = gated.match(make_frame(1, scene_.render(0, 0, 1.0, 1)), make_frame(2, scene_.render(-6, 1, 1.0, 2)));
  ASSERT_GE(matches.size(), 100u);
  for (const PixelMatch& m : matches) {
    const double dx = circular_dx(m.prev.x, m.cur.x, 1024), dy = m.cur.y - m.prev.y;
    EXPECT_LE(std::hypot(dx, dy), 10.0 + 1e-3);
  }
  DescriptorFrontend blocked = make({{"max_displacement_px", 10.0}});
  const auto& none = blocked.match(make_frame(1, scene_.render(0, 0, 1.0, 1)), make_frame(2, scene_.render(40, 0, 1.0, 2)));
  const auto stats = lvo::test::displacement_stats(none, 40.0, 0.0, 1.0, 1024);
  EXPECT_EQ(stats.within, 0u);  // the true motion is outside the gate
}

TEST_P(DescriptorFrontendTest, TimingOnA1024x128Sequence) {
  DescriptorFrontend frontend = make();
  std::vector<lvo::image::FrameImage> frames;
  for (int i = 0; i < 6; ++i) frames.push_back(make_frame(static_cast<uint64_t>(i), scene_.render(2.0 * i, 0, 1.0, static_cast<uint64_t>(i))));
  frontend.match(frames[0], frames[1]);  // warm-up
  const auto t0 = std::chrono::steady_clock::now();
  size_t matched = 0;
  for (size_t i = 2; i < frames.size(); ++i) matched += frontend.match(frames[i - 1], frames[i]).size();
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / 4.0;
  RecordProperty("ms_per_frame", std::to_string(ms));
  std::cout << "[ timing ] " << GetParam().name << ": " << ms << " ms per 1024x128 frame (detect + describe + match), "
            << matched / 4 << " matches\n";
  EXPECT_GE(matched / 4, 200u);
}

INSTANTIATE_TEST_SUITE_P(Frontends, DescriptorFrontendTest,
                         ::testing::Values(Flavour{"orb", orb_param_specs, make_orb_frontend},
                                           Flavour{"brisk", brisk_param_specs, make_brisk_frontend}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
