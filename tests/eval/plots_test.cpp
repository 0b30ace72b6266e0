// The plotting primitives: tick placement, to-scale views, empty panels, PNG output.
#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "lvo/errors.hpp"
#include "lvo/eval/plots.hpp"
#include "support/test_data.hpp"

namespace lvo::test {
namespace {

using eval::nice_ticks;

TEST(Plots, NiceTicksAreRoundAndInside) {
  EXPECT_EQ(nice_ticks(0.0, 10.0, 6), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(nice_ticks(0.0, 10.0, 5), (std::vector<double>{0, 5, 10}));  // at most 5
  const std::vector<double> fine = nice_ticks(-0.13, 0.42, 6);
  const std::vector<double> expected = {-0.1, 0.0, 0.1, 0.2, 0.3, 0.4};
  ASSERT_EQ(fine.size(), expected.size());
  for (size_t k = 0; k < fine.size(); ++k) EXPECT_NEAR(fine[k], expected[k], 1e-12);
  EXPECT_EQ(nice_ticks(-0.13, 0.42, 5), (std::vector<double>{0.0, 0.2, 0.4}));  // 0.1 would give 6
  const std::vector<double> t = nice_ticks(1234.5, 1239.9, 4);
  ASSERT_FALSE(t.empty());
  EXPECT_GE(t.front(), 1234.5);
  EXPECT_LE(t.back(), 1239.9);
  EXPECT_EQ(nice_ticks(5.0, 5.0, 5).size(), 1u);  // degenerate range: no infinite loop
}

/// Bounding box of the pixels of exactly `color`.
cv::Rect drawn_box(const cv::Mat& img, const cv::Scalar& color) {
  cv::Mat mask;
  cv::inRange(img, color, color, mask);
  std::vector<cv::Point> points;
  cv::findNonZero(mask, points);
  if (points.empty()) return {};
  cv::Point lo = points.front(), hi = points.front();
  for (const cv::Point& p : points) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
  return {lo, hi + cv::Point(1, 1)};
}

TEST(Plots, EqualAspectDrawsASquareAsASquare) {
  eval::PlotFigure f;
  f.title = "square";
  f.width_px = 1200;  // deliberately not square
  f.height_px = 600;
  eval::PlotPanel p;
  p.x_label = "x [m]";
  p.y_label = "y [m]";
  p.equal_aspect = true;
  eval::PlotSeries s;
  s.x = {0, 10, 10, 0, 0};
  s.y = {0, 0, 10, 10, 0};
  s.color = cv::Scalar(0, 0, 255);
  s.thickness = 3;  // anti-aliased: only a thick line has pixels of exactly its colour
  p.series.push_back(s);
  f.panels.push_back(p);
  const cv::Rect box = drawn_box(eval::render_figure(f), s.color);
  ASSERT_GT(box.area(), 100);
  EXPECT_NEAR(box.width, box.height, 3);
}

TEST(Plots, EmptyPanelStillDrawsAxesAndNote) {
  eval::PlotFigure f;
  f.title = "nothing";
  eval::PlotPanel p;
  p.x_label = "t [s]";
  p.y_label = "e [m]";
  p.note = "no data";
  f.panels.push_back(p);
  const cv::Mat img = eval::render_figure(f);
  EXPECT_EQ(img.size(), cv::Size(1200, 800));
  EXPECT_GT(cv::countNonZero(img.reshape(1) < 128), 500);  // frame, ticks, labels
}

TEST(Plots, WritePngFailsClearly) {
  const cv::Mat img(10, 10, CV_8UC3, cv::Scalar::all(255));
  EXPECT_THROW(eval::write_png(img, "/nonexistent/dir/x.png"), InputError);
  TempDir dir;
  const std::string path = (dir.path() / "x.png").string();
  eval::write_png(img, path);
  EXPECT_EQ(cv::imread(path).size(), cv::Size(10, 10));
}

}  // namespace
}  // namespace lvo::test
