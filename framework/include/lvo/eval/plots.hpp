#pragma once
// A small plotting library on OpenCV for the evaluation pictures: line/marker series on axes
// with ticks, units, grid, legend and titles; several panels per figure. No other plotting
// dependency: the framework already links OpenCV, and PNGs are all the report needs.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace lvo::eval {

enum class SeriesStyle { Line, Markers, LineMarkers };

struct PlotSeries {
  std::string name;            ///< legend text; empty = not in the legend
  std::vector<double> x, y;    ///< same length; a NaN in either breaks the line
  cv::Scalar color{0, 0, 0};   ///< BGR
  SeriesStyle style = SeriesStyle::Line;
  int thickness = 2;           ///< px
};

struct PlotPanel {
  std::string title;
  std::string x_label;         ///< with the unit, e.g. "time [s]"
  std::string y_label;
  std::vector<PlotSeries> series;
  bool equal_aspect = false;   ///< 1 unit is as long on x as on y (trajectory views)
  std::string note;            ///< centred in the plot area, e.g. why there is no data
};

struct PlotFigure {
  std::string title;           ///< top line; should name the config and the input
  int width_px = 1200;
  int height_px = 800;
  int rows = 1, cols = 1;      ///< panel grid, filled row by row
  std::vector<PlotPanel> panels;
};

/// Draws the figure on a white BGR image of width_px x height_px.
cv::Mat render_figure(const PlotFigure& figure);

/// Writes a PNG; throws InputError naming the path when that fails.
void write_png(const cv::Mat& image, const std::string& path);

/// The i-th colour of a colour-blind-safe palette (Okabe-Ito; cycles), BGR. Ground truth is black.
cv::Scalar series_color(size_t index);
inline const cv::Scalar kGroundTruthColor{0, 0, 0};

/// At most about `max_ticks` round values (1, 2, 5 x 10^k steps) inside [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int max_ticks);

}  // namespace lvo::eval
