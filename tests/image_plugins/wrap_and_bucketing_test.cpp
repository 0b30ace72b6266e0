// Building blocks of the frontends: seam arithmetic, wrap padding, bucketing, ABI conversions.
#include <gtest/gtest.h>

#include <set>

#include "frame_input.hpp"
#include "grid_bucketing.hpp"
#include "lvo/sdk/opencv.hpp"
#include "pixel_match.hpp"
#include "wrap_padding.hpp"

namespace {

using namespace lvo::image;

TEST(WrapPadding, SeamArithmetic) {
  EXPECT_NEAR(wrap_point({1024.2f, 3.0f}, 1024).x, 0.2f, 1e-4);
  EXPECT_NEAR(wrap_point({-0.7f, 3.0f}, 1024).x, 1023.3f, 1e-4);
  EXPECT_FLOAT_EQ(wrap_point({-0.4f, 3.0f}, 1024).x, -0.4f);  // still inside pixel 0
  EXPECT_FLOAT_EQ(wrap_point({5.0f, 3.0f}, 1024).y, 3.0f);
  EXPECT_FLOAT_EQ(circular_dx(1020.0f, 3.0f, 1024), 7.0f);
  EXPECT_FLOAT_EQ(circular_dx(3.0f, 1020.0f, 1024), -7.0f);
  EXPECT_FLOAT_EQ(circular_dx(10.0f, 12.5f, 1024), 2.5f);
}

TEST(WrapPadding, BandsCopyTheOtherSideAndMirrorRows) {
  cv::Mat img(4, 10, CV_8UC1);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 10; ++c) img.at<uint8_t>(r, c) = static_cast<uint8_t>(10 * r + c);
  cv::Mat mask(img.size(), CV_8UC1, cv::Scalar(255));
  mask.at<uint8_t>(1, 1) = 0;
  const PaddedFrame p = pad_for_wrap(img, mask, 3, 2);
  ASSERT_EQ(p.image.size(), cv::Size(16, 8));
  EXPECT_EQ(p.image.at<uint8_t>(2, 0), img.at<uint8_t>(0, 7));   // left band = last columns
  EXPECT_EQ(p.image.at<uint8_t>(2, 13), img.at<uint8_t>(0, 0));  // right band = first columns
  EXPECT_EQ(p.image.at<uint8_t>(1, 3), img.at<uint8_t>(1, 0));   // reflect-101 above row 0
  EXPECT_EQ(cv::countNonZero(p.pick_mask), 4 * 10 - 1);          // only the original area is pickable
  EXPECT_EQ(p.pick_mask.at<uint8_t>(3, 4), 0);
  EXPECT_EQ(p.to_original(p.to_padded({9.2f, 1.0f})), cv::Point2f(9.2f, 1.0f));
  EXPECT_FLOAT_EQ(p.to_original({13.0f + 1.0f, 2.0f}).x, 1.0f);  // right band maps to the start
  const PaddedFrame tiny = pad_for_wrap(cv::Mat(1, 1, CV_8UC1, cv::Scalar(5)), cv::Mat(), 50, 50);
  EXPECT_EQ(tiny.band_x, 1);
  EXPECT_EQ(tiny.image.size(), cv::Size(3, 101));
}

TEST(WrapPadding, ErosionWrapsButTheBeamFanEndsDoNotErode) {
  cv::Mat mask(5, 20, CV_8UC1, cv::Scalar(255));
  mask.col(0).setTo(0);
  const cv::Mat eroded = erode_mask_wrapped(mask, 1);
  EXPECT_EQ(eroded.at<uint8_t>(2, 19), 0);  // neighbour of column 0 across the seam
  EXPECT_EQ(eroded.at<uint8_t>(2, 1), 0);
  EXPECT_NE(eroded.at<uint8_t>(2, 2), 0);
  EXPECT_NE(eroded.at<uint8_t>(0, 10), 0);  // top row is not an invalid neighbour
}

TEST(GridBucketing, TakesEveryCellsBestBeforeAnyCellsSecond) {
  // Cell (0,0) holds 10 strong points, each other cell of a 4 x 1 grid holds one weak point.
  std::vector<cv::Point2f> pts;
  std::vector<float> resp;
  for (int i = 0; i < 10; ++i) {
    pts.emplace_back(1.0f + static_cast<float>(i), 5.0f);
    resp.push_back(100.0f + static_cast<float>(i));
  }
  for (int c = 1; c < 4; ++c) {
    pts.emplace_back(16.0f * static_cast<float>(c) + 3.0f, 5.0f);
    resp.push_back(1.0f);
  }
  const std::vector<int> kept = bucket_select(pts, resp, {64, 16}, 16, 5);
  ASSERT_EQ(kept.size(), 5u);
  EXPECT_EQ(kept[0], 9);  // the strongest rank-0 point
  const std::set<int> chosen(kept.begin(), kept.end());
  EXPECT_TRUE(chosen.count(10) && chosen.count(11) && chosen.count(12));  // every weak cell got its one
  EXPECT_TRUE(chosen.count(8));  // the fifth slot: second-best of the dense cell
  EXPECT_TRUE(bucket_select(pts, resp, {64, 16}, 16, 0).empty());
  EXPECT_EQ(bucket_select(pts, resp, {64, 16}, 16, 100).size(), pts.size());
}

lvo_frame_view frame_view(const cv::Mat& image, const cv::Mat& mask, uint64_t id) {
  lvo_frame_view f{};
  f.struct_size = sizeof(lvo_frame_view);
  f.frame_id = id;
  f.image = lvo::sdk::view_of(image);
  f.mask = lvo::sdk::view_of(mask);
  return f;
}

TEST(FrameInput, AcceptsU8U16F32AndRejectsContractViolations) {
  cv::Mat mask(4, 6, CV_8UC1, cv::Scalar(255));
  cv::Mat u8(4, 6, CV_8UC1, cv::Scalar(3));
  FrameImage f = to_frame_image(frame_view(u8, mask, 7));
  EXPECT_EQ(f.id, 7u);
  EXPECT_EQ(f.image.data, u8.data);  // no copy for U8

  cv::Mat u16(4, 6, CV_16UC1, cv::Scalar(1000));
  u16.at<uint16_t>(0, 0) = 3000;
  f = to_frame_image(frame_view(u16, mask, 8));
  EXPECT_EQ(f.image.type(), CV_8UC1);
  EXPECT_EQ(f.image.at<uint8_t>(0, 0), 255);
  EXPECT_EQ(f.image.at<uint8_t>(1, 1), 0);

  cv::Mat f32(4, 6, CV_32FC1, cv::Scalar(0.5f));
  f32.at<float>(0, 0) = std::nanf("");
  f32.at<float>(0, 1) = 1.5f;
  f = to_frame_image(frame_view(f32, mask, 9));
  EXPECT_EQ(f.image.at<uint8_t>(0, 0), 0);
  EXPECT_EQ(f.image.at<uint8_t>(0, 1), 255);

  lvo_frame_view bad = frame_view(u8, mask, 1);
  bad.image.format = 99;
  EXPECT_THROW(to_frame_image(bad), lvo::sdk::InvalidInput);
  bad = frame_view(u8, mask, 1);
  bad.mask.width = 5;
  EXPECT_THROW(to_frame_image(bad), lvo::sdk::InvalidInput);
  bad = frame_view(u8, u16, 1);  // mask must be U8
  EXPECT_THROW(to_frame_image(bad), lvo::sdk::InvalidInput);
  bad = frame_view(u8, mask, 1);
  bad.image.stride_bytes = 2;
  EXPECT_THROW(to_frame_image(bad), lvo::sdk::InvalidInput);
  bad = frame_view(u8, mask, 1);
  bad.image.data = nullptr;
  EXPECT_THROW(to_frame_image(bad), lvo::sdk::InvalidInput);
  bad = frame_view(u8, mask, 1);
  bad.image.height = -4;
  EXPECT_THROW(to_frame_image(bad), lvo::sdk::InvalidInput);

  // A view into a larger buffer (stride > width) is read in place, row by row.
  cv::Mat big(8, 16, CV_8UC1, cv::Scalar(0));
  big(cv::Rect(2, 1, 6, 4)).setTo(9);
  FrameImage strided = to_frame_image(frame_view(big(cv::Rect(2, 1, 6, 4)), mask, 3));
  EXPECT_EQ(strided.image.step[0], 16u);
  EXPECT_EQ(cv::countNonZero(strided.image == 9), 24);

  FrameImage small = to_frame_image(frame_view(cv::Mat(2, 2, CV_8UC1), cv::Mat(2, 2, CV_8UC1), 2));
  EXPECT_THROW(require_same_size(small, to_frame_image(frame_view(u8, mask, 1))), lvo::sdk::InvalidInput);
}

TEST(PixelMatch, AbiConventionPutsPixelCentresAtHalfIntegersAndWrapsColumns) {
  const lvo_correspondence_2d c = to_abi({{0.0f, 0.0f}, {1023.6f, 5.0f}, 0.75f}, 1024);
  EXPECT_FLOAT_EQ(c.u_prev, 0.5f);
  EXPECT_FLOAT_EQ(c.v_prev, 0.5f);
  EXPECT_NEAR(c.u_cur, 0.1f, 1e-4);  // past the last column's right edge: column 0
  EXPECT_FLOAT_EQ(c.v_cur, 5.5f);
  EXPECT_FLOAT_EQ(c.score, 0.75f);

  CorrespondenceBuffer buffer;
  lvo_correspondences_2d_out out{};
  out.struct_size = sizeof(out);
  buffer.publish({{{1, 2}, {3, 4}, 1.0f}}, 1024, 10, 20, out);
  ASSERT_EQ(out.count, 1u);
  EXPECT_FLOAT_EQ(out.data[0].u_cur, 3.5f);
  EXPECT_EQ(out.num_features_prev, 10u);
  EXPECT_EQ(out.num_features_cur, 20u);
  lvo_correspondences_2d_out old{};  // a host built before the diagnostics existed
  old.struct_size = offsetof(lvo_correspondences_2d_out, num_features_prev);
  old.num_features_prev = 12345;
  buffer.publish({}, 1024, 10, 20, old);
  EXPECT_EQ(old.count, 0u);
  EXPECT_EQ(old.num_features_prev, 12345u);  // not covered by its struct_size: untouched
}

}  // namespace
