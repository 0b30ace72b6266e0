// OrbDetector must find exactly cv::ORB's keypoints (positions, scores, angles, levels, order):
// the orb frontend's features, and so its matches, are then those of cv::ORB.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "default_params.hpp"
#include "descriptor_frontend.hpp"
#include "feature_detectors.hpp"
#include "frontend_params.hpp"
#include "identical_matches.hpp"
#include "orb_detection.hpp"
#include "synthetic_scene.hpp"
#include "wrap_padding.hpp"

namespace {

using namespace lvo::image;

void expect_same(const std::vector<cv::KeyPoint>& got, const std::vector<cv::KeyPoint>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].pt, want[i].pt) << i;
    ASSERT_EQ(got[i].response, want[i].response) << i;
    ASSERT_EQ(got[i].angle, want[i].angle) << i;
    ASSERT_EQ(got[i].octave, want[i].octave) << i;
    ASSERT_EQ(got[i].size, want[i].size) << i;
  }
}

struct Case {
  OrbConfig orb;
  int detections;
  double dropout;
};

class OrbDetection : public ::testing::TestWithParam<Case> {};

TEST_P(OrbDetection, FindsExactlyTheKeypointsOfCvOrbOnAPaddedMaskedFrame) {
  const Case& c = GetParam();
  lvo::test::SyntheticScene scene({1024, 128, 5.0, 21});
  FrameImage frame = lvo::test::make_frame(1, scene.render(0.3, 0.2, 2.0, 5));
  lvo::test::add_dropouts(frame, c.dropout, 9);
  const int band = orb_band_px(c.orb);
  const PaddedFrame padded = pad_for_wrap(frame.image, erode_mask_wrapped(frame.mask, 1), band, band);
  std::vector<cv::KeyPoint> want, got;
  make_orb(c.orb, c.detections)->detect(padded.image, want, padded.pick_mask);
  OrbDetector detector(c.orb, c.detections);
  detector.detect(padded.image, padded.pick_mask, got);
  EXPECT_GT(want.size(), 100u);
  expect_same(got, want);
  detector.detect(padded.image, padded.pick_mask, got);  // buffers reused: same again
  expect_same(got, want);
  // With two OpenCV threads (FAST in two row bands, keypoints split): the same.
  const int threads = cv::getNumThreads();
  cv::setNumThreads(2);
  detector.detect(padded.image, padded.pick_mask, got);
  cv::setNumThreads(threads);
  expect_same(got, want);
  // Without a mask too (FAST over the whole image).
  make_orb(c.orb, c.detections)->detect(padded.image, want);
  detector.detect(padded.image, cv::Mat(), got);
  expect_same(got, want);
}

// describe(): orientations and descriptors of a selection of the detected keypoints (in another
// order, as bucketing leaves them) are exactly cv::ORB's compute() of them with detect()'s angles.
TEST_P(OrbDetection, DescribesASelectionExactlyAsCvOrbCompute) {
  const Case& c = GetParam();
  lvo::test::SyntheticScene scene({1024, 128, 5.0, 23});
  FrameImage frame = lvo::test::make_frame(1, scene.render(0.7, 0.1, 2.0, 3));
  lvo::test::add_dropouts(frame, c.dropout, 4);
  const int band = orb_band_px(c.orb);
  const PaddedFrame padded = pad_for_wrap(frame.image, erode_mask_wrapped(frame.mask, 1), band, band);
  OrbDetector detector(c.orb, c.detections);
  std::vector<cv::KeyPoint> oriented, plain;
  detector.detect(padded.image, padded.pick_mask, oriented);
  detector.detect(padded.image, padded.pick_mask, plain, false);
  ASSERT_EQ(oriented.size(), plain.size());
  if (!detector.can_describe()) GTEST_SKIP() << "patch 31: cv::ORB describes";
  // Every third keypoint, last first (levels out of order), plus two at the image border.
  std::vector<cv::KeyPoint> want, got;
  for (size_t i = oriented.size(); i-- > 0;)
    if (i % 3 == 0) {
      want.push_back(oriented[i]);
      got.push_back(plain[i]);
    }
  cv::KeyPoint edge = plain.front();
  edge.pt = cv::Point2f(2, 2);
  got.push_back(edge);
  edge.angle = 0;
  want.push_back(edge);
  cv::Mat want_desc, got_desc;
  make_orb(c.orb, c.detections)->compute(padded.image, want, want_desc);
  detector.describe(got, got_desc);
  expect_same(got, want);
  ASSERT_EQ(got_desc.size(), want_desc.size());
  EXPECT_EQ(cv::norm(got_desc, want_desc, cv::NORM_HAMMING), 0);
  // Nothing kept: no descriptors.
  std::vector<cv::KeyPoint> none;
  detector.describe(none, got_desc);
  EXPECT_TRUE(got_desc.empty());
}

// The orb frontend as the plugin builds it (OrbDetector detects and describes) gives the features
// and matches of the same frontend with cv::ORB describing.
TEST(OrbFrontend, FeaturesAndMatchesAreThoseOfCvOrbDescribing) {
  for (const double patch : {19.0, 31.0}) {
    lvo::test::DefaultParams p(orb_param_specs(), {{"patch_size_px", patch}});
    DescriptorFrontend fast = make_orb_frontend(p.params());
    const OrbConfig orb = orb_config(p.params());
    const DescriptorFrontendConfig config = descriptor_frontend_config(p.params());
    const int detections = config.max_features * config.detect_oversample;
    auto detector = std::make_shared<OrbDetector>(orb, detections);
    DescriptorFrontend reference(make_orb(orb, detections), orb_band_px(orb), config,
                                 [detector](const cv::Mat& image, const cv::Mat& mask, std::vector<cv::KeyPoint>& k) {
                                   detector->detect(image, mask, k);
                                 });
    lvo::test::SyntheticScene scene({1024, 128, 5.0, 31});
    std::vector<FrameImage> frames;
    for (int i = 0; i < 4; ++i) {
      frames.push_back(lvo::test::make_frame(static_cast<uint64_t>(i + 1), scene.render(3.0 * i, 0.3 * i, 1.5, static_cast<uint64_t>(i))));
      lvo::test::add_dropouts(frames.back(), 0.02, static_cast<uint64_t>(i + 7));
    }
    for (const FrameImage& f : frames) {
      const FeatureSet a = fast.detect_and_describe(f), b = reference.detect_and_describe(f);
      expect_same(a.keypoints, b.keypoints);
      ASSERT_EQ(a.descriptors.size(), b.descriptors.size());
      EXPECT_EQ(cv::norm(a.descriptors, b.descriptors, cv::NORM_HAMMING), 0);
    }
    for (size_t i = 1; i < frames.size(); ++i)
      lvo::test::expect_identical(fast.match(frames[i - 1], frames[i]), reference.match(frames[i - 1], frames[i]),
                                  "patch " + std::to_string(patch) + " step " + std::to_string(i));
  }
}

INSTANTIATE_TEST_SUITE_P(Configs, OrbDetection,
                         ::testing::Values(Case{OrbConfig{}, 4000, 0.0}, Case{OrbConfig{}, 4000, 0.05},
                                           Case{OrbConfig{}, 500, 0.02}, Case{OrbConfig{20, 6, 1.3, 25}, 2000, 0.02},
                                           Case{OrbConfig{7, 1, 1.2, 9}, 3000, 0.0}));

}  // namespace

namespace {

void expect_same_fast(const cv::Mat& img, int threshold, const std::string& what) {
  std::vector<cv::KeyPoint> want, got;
  cv::FAST(img, want, threshold, true);
  lvo::image::fast_corners(img, threshold, got);
  ASSERT_EQ(got.size(), want.size()) << what;
  for (size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].pt, want[i].pt) << what << " " << i;
    ASSERT_EQ(got[i].response, want[i].response) << what << " " << i;
    ASSERT_EQ(got[i].size, want[i].size) << what << " " << i;
    ASSERT_EQ(got[i].angle, want[i].angle) << what << " " << i;
    ASSERT_EQ(got[i].octave, want[i].octave) << what << " " << i;
  }
}

// fast_corners is cv::FAST with non-maximum suppression: scene images, noise (many corners, ties
// between neighbours, extreme contrasts), a submatrix, sizes around the SIMD block of 32.
TEST(FastCorners, SameKeypointsAsCvFast) {
  lvo::test::SyntheticScene scene({1024, 128, 5.0, 21});
  const cv::Mat scene_img = lvo::test::make_frame(1, scene.render(0.3, 0.2, 2.0, 5)).image;
  cv::Mat noise(97, 301, CV_8UC1), coarse(64, 200, CV_8UC1), binary;
  cv::RNG rng(5);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  rng.fill(coarse, cv::RNG::UNIFORM, 0, 8);
  coarse *= 32;
  cv::threshold(noise, binary, 127, 255, cv::THRESH_BINARY);
  for (int t : {1, 5, 10, 20, 40, 100, 254}) {
    const std::string at = " threshold " + std::to_string(t);
    expect_same_fast(scene_img, t, "scene" + at);
    expect_same_fast(scene_img(cv::Rect(13, 5, 700, 101)), t, "scene roi" + at);
    expect_same_fast(noise, t, "noise" + at);
    expect_same_fast(coarse, t, "coarse" + at);
    expect_same_fast(binary, t, "binary" + at);
    for (int w : {7, 20, 37, 38, 39, 70})
      expect_same_fast(noise(cv::Rect(0, 0, w, 40)), t, "noise width " + std::to_string(w) + at);
  }
  expect_same_fast(noise(cv::Rect(0, 0, 50, 6)), 10, "too few rows");
}

}  // namespace
