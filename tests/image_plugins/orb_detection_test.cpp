// OrbDetector must find exactly cv::ORB's keypoints (positions, scores, angles, levels, order):
// the orb frontend's features, and so its matches, are then those of cv::ORB.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "feature_detectors.hpp"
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

INSTANTIATE_TEST_SUITE_P(Configs, OrbDetection,
                         ::testing::Values(Case{OrbConfig{}, 4000, 0.0}, Case{OrbConfig{}, 4000, 0.05},
                                           Case{OrbConfig{}, 500, 0.02}, Case{OrbConfig{20, 6, 1.3, 25}, 2000, 0.02},
                                           Case{OrbConfig{7, 1, 1.2, 9}, 3000, 0.0}));

}  // namespace
