// AutoExposure against the SDK behaviour of FORMATS.md 5.3, on synthetic images whose
// percentiles are known in closed form.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "auto_exposure.hpp"

namespace {

using lvo::image::AutoExposure;
using lvo::image::AutoExposureConfig;

// 200 x 200 ramp: values offset + 1, offset + 2, ..., offset + 40000 in raster order.
cv::Mat ramp(float offset = 0.0f, float step = 1.0f) {
  cv::Mat m(200, 200, CV_32FC1);
  for (int i = 0; i < 40000; ++i) m.at<float>(i / 200, i % 200) = offset + step * static_cast<float>(i + 1);
  return m;
}

AutoExposureConfig every_frame_undamped() {
  AutoExposureConfig c;
  c.damping = 0.0;
  c.update_every = 1;
  c.sample_stride = 1;
  return c;
}

double fraction_where(const cv::Mat& m, bool (*pred)(float)) {
  int n = 0;
  for (int i = 0; i < static_cast<int>(m.total()); ++i) n += pred(m.at<float>(i / m.cols, i % m.cols)) ? 1 : 0;
  return static_cast<double>(n) / static_cast<double>(m.total());
}

TEST(AutoExposure, StretchesPercentilesToTheirTargets) {
  // Values 10001..50000: zero would map below 0, so the linear (lo -> p_lo, hi -> 1 - p_hi) branch applies.
  AutoExposure ae(every_frame_undamped());
  cv::Mat img = ramp(10000.0f);
  ae.apply(img);
  // lo = floor(0.1 n)-th smallest (0-based) = 10001 + 4000, hi = sorted[n - 1 - 4000].
  EXPECT_DOUBLE_EQ(ae.lo_state(), 14001.0);
  EXPECT_DOUBLE_EQ(ae.hi_state(), 46000.0);
  EXPECT_NEAR(img.at<float>(4000 / 200, 4000 % 200), 0.1, 1e-6);    // the lo sample
  EXPECT_NEAR(img.at<float>(35999 / 200, 35999 % 200), 0.9, 1e-6);  // the hi sample
  EXPECT_NEAR(fraction_where(img, [](float x) { return x < 0.1f - 1e-6f; }), 0.1, 1e-3);
  EXPECT_NEAR(fraction_where(img, [](float x) { return x > 0.9f + 1e-6f; }), 0.1, 1e-3);
  double lo = 0, hi = 0;
  cv::minMaxLoc(img, &lo, &hi);
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 1.0);
}

TEST(AutoExposure, KeepsZeroAtZeroWhenTheStretchWouldLiftIt) {
  // Squared ramp: lo is tiny next to hi, so (0 - lo) g + p_lo > 0 and the SDK maps x -> x (1 - p_hi) / hi.
  AutoExposure ae(every_frame_undamped());
  cv::Mat img(200, 200, CV_32FC1);
  for (int i = 0; i < 40000; ++i) img.at<float>(i / 200, i % 200) = static_cast<float>(i + 1) * static_cast<float>(i + 1);
  cv::Mat original = img.clone();
  ae.apply(img);
  const double hi = ae.hi_state();
  EXPECT_DOUBLE_EQ(hi, 36000.0 * 36000.0);
  EXPECT_NEAR(img.at<float>(0, 0), original.at<float>(0, 0) * 0.9 / hi, 1e-9);
  EXPECT_NEAR(img.at<float>(35999 / 200, 35999 % 200), 0.9, 1e-6);
}

TEST(AutoExposure, IgnoresZerosAndMaskedPixelsInTheStatistics) {
  AutoExposure plain(every_frame_undamped()), with_junk(every_frame_undamped());
  cv::Mat a = ramp(100.0f);
  plain.apply(a);
  // Same valid values, plus as many zeros (no data) and as many huge masked-out values.
  cv::Mat b(200, 600, CV_32FC1, cv::Scalar(0.0f));
  ramp(100.0f).copyTo(b(cv::Rect(0, 0, 200, 200)));
  b(cv::Rect(400, 0, 200, 200)).setTo(1e9f);
  cv::Mat mask(b.size(), CV_8UC1, cv::Scalar(255));
  mask(cv::Rect(400, 0, 200, 200)).setTo(0);
  with_junk.apply(b, mask);
  EXPECT_DOUBLE_EQ(with_junk.lo_state(), plain.lo_state());
  EXPECT_DOUBLE_EQ(with_junk.hi_state(), plain.hi_state());
  EXPECT_FLOAT_EQ(b.at<float>(0, 0), a.at<float>(0, 0));
  EXPECT_FLOAT_EQ(b.at<float>(0, 300), 0.0f);  // zero stays black
}

TEST(AutoExposure, DampsThePercentilesAndRemeasuresEveryNthFrame) {
  AutoExposureConfig c;  // SDK defaults: damping 0.9, update every 3 frames
  c.sample_stride = 1;
  AutoExposure ae(c);
  cv::Mat frame = ramp(10000.0f);
  ae.apply(frame);  // frame 0: measured, state initialised to it
  const double lo_a = ae.lo_state(), hi_a = ae.hi_state();
  EXPECT_DOUBLE_EQ(lo_a, 14001.0);
  // Frames 1 and 2 are brighter but not measured: the state must not move.
  for (int i = 1; i <= 2; ++i) {
    frame = ramp(10000.0f, 2.0f);
    ae.apply(frame);
    EXPECT_DOUBLE_EQ(ae.lo_state(), lo_a) << "frame " << i;
    EXPECT_DOUBLE_EQ(ae.hi_state(), hi_a) << "frame " << i;
  }
  // Frame 3 is measured: lo_b = 10000 + 2 * 4001, hi_b = 10000 + 2 * 36000; state moves 10 % of the way.
  frame = ramp(10000.0f, 2.0f);
  ae.apply(frame);
  const double lo_b = 18002.0, hi_b = 82000.0;
  EXPECT_NEAR(ae.lo_state(), 0.9 * lo_a + 0.1 * lo_b, 1e-6);
  EXPECT_NEAR(ae.hi_state(), 0.9 * hi_a + 0.1 * hi_b, 1e-6);
  // Frame 4 (not measured) keeps smoothing towards the last measurement.
  const double lo_3 = ae.lo_state();
  frame = ramp(10000.0f, 2.0f);
  ae.apply(frame);
  EXPECT_NEAR(ae.lo_state(), 0.9 * lo_3 + 0.1 * lo_b, 1e-6);
}

TEST(AutoExposure, ResetForgetsTheState) {
  AutoExposureConfig c;
  c.sample_stride = 1;
  AutoExposure ae(c);
  cv::Mat a = ramp(10000.0f);
  ae.apply(a);
  ae.reset();
  EXPECT_FALSE(ae.initialized());
  cv::Mat b = ramp(10000.0f, 2.0f);
  ae.apply(b);  // initialises straight to b's percentiles, no memory of a
  EXPECT_DOUBLE_EQ(ae.lo_state(), 18002.0);
  EXPECT_DOUBLE_EQ(ae.hi_state(), 82000.0);
}

TEST(AutoExposure, TooFewSamplesKeepsTheOutputInRangeAndTheStateUnchanged) {
  AutoExposure ae(every_frame_undamped());
  cv::Mat sparse(100, 100, CV_32FC1, cv::Scalar(0.0f));
  sparse.at<float>(5, 5) = 4000.0f;
  sparse.at<float>(6, 6) = 1000.0f;  // 2 samples < 100
  ae.apply(sparse);
  EXPECT_FALSE(ae.initialized());
  EXPECT_FLOAT_EQ(sparse.at<float>(5, 5), 1.0f);  // fallback: scaled by the maximum
  EXPECT_FLOAT_EQ(sparse.at<float>(6, 6), 0.25f);

  cv::Mat full = ramp(10000.0f);
  ae.apply(full);
  const double lo = ae.lo_state();
  cv::Mat sparse_again(100, 100, CV_32FC1, cv::Scalar(0.0f));
  sparse_again.at<float>(1, 1) = 5.0f;
  ae.apply(sparse_again);
  EXPECT_DOUBLE_EQ(ae.lo_state(), lo);  // state kept (the SDK would skip the frame entirely)
}

TEST(AutoExposure, HandlesEmptyConstantAndNonFiniteImages) {
  AutoExposure ae(every_frame_undamped());
  cv::Mat empty(0, 0, CV_32FC1);
  EXPECT_NO_THROW(ae.apply(empty));
  cv::Mat constant(50, 50, CV_32FC1, cv::Scalar(7.0f));
  ae.apply(constant);  // hi == lo: g is infinite -> x * 0.5 / hi
  EXPECT_FLOAT_EQ(constant.at<float>(0, 0), 0.5f);
  cv::Mat nan_image = ramp(10000.0f);
  nan_image.at<float>(0, 0) = std::nanf("");
  nan_image.at<float>(0, 1) = std::numeric_limits<float>::infinity();
  ae.apply(nan_image);
  EXPECT_FLOAT_EQ(nan_image.at<float>(0, 0), 0.0f);
  EXPECT_FLOAT_EQ(nan_image.at<float>(0, 1), 1.0f);
}

TEST(AutoExposure, RejectsImpossibleConfigurations) {
  AutoExposureConfig c;
  c.lo_fraction = 0.6;
  c.hi_fraction = 0.5;
  EXPECT_THROW(AutoExposure{c}, std::invalid_argument);
  c = {};
  c.damping = 1.0;
  EXPECT_THROW(AutoExposure{c}, std::invalid_argument);
}

}  // namespace
