// Rendering of PlotFigure with OpenCV drawing calls (docs/METRICS.md "Pictures").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "lvo/errors.hpp"
#include "lvo/eval/plots.hpp"

namespace lvo::eval {

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTickScale = 0.45, kLabelScale = 0.55, kPanelTitleScale = 0.6, kFigureTitleScale = 0.75;
constexpr int kFigureTitleBand_px = 44;
constexpr int kLineShift = 4;  // cv::line fractional bits: sub-pixel positions for smooth AA lines
const cv::Scalar kBlack(0, 0, 0), kGrid(228, 228, 228), kWhite(255, 255, 255), kNoteColor(90, 90, 90);

/// Hershey fonts only have ASCII: UTF-8 sequences become one '?'.
std::string ascii(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (c >= 0x20 && c < 0x7f) out += static_cast<char>(c);
    else if (c >= 0xc0) out += '?';  // lead byte; continuation bytes (0x80..0xbf) are dropped
  }
  return out;
}

cv::Size text_size(const std::string& text, double scale, int* baseline = nullptr) {
  int b = 0;
  const cv::Size s = cv::getTextSize(ascii(text), kFont, scale, 1, &b);
  if (baseline) *baseline = b;
  return s;
}

void put_text(cv::Mat& img, const std::string& text, cv::Point bottom_left, double scale, const cv::Scalar& color) {
  cv::putText(img, ascii(text), bottom_left, kFont, scale, color, 1, cv::LINE_AA);
}

/// The largest scale <= `scale` at which `text` fits in `max_width_px`.
double fitting_scale(const std::string& text, double scale, int max_width_px) {
  while (scale > 0.3 && text_size(text, scale).width > max_width_px) scale *= 0.92;
  return scale;
}

void put_text_centered(cv::Mat& img, const std::string& text, cv::Point center, double scale, const cv::Scalar& color,
                       int max_width_px) {
  scale = fitting_scale(text, scale, max_width_px);
  const cv::Size s = text_size(text, scale);
  put_text(img, text, {center.x - s.width / 2, center.y + s.height / 2}, scale, color);
}

/// Text turned 90 degrees counter-clockwise (y-axis label), centred on `center`.
void put_vertical_text(cv::Mat& img, const std::string& text, cv::Point center, double scale, int max_length_px) {
  scale = fitting_scale(text, scale, max_length_px);
  int baseline = 0;
  const cv::Size s = text_size(text, scale, &baseline);
  cv::Mat patch(s.height + baseline + 4, s.width + 4, CV_8UC3, kWhite);
  put_text(patch, text, {2, s.height + 2}, scale, kBlack);
  cv::Mat rotated;
  cv::rotate(patch, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect wanted(center.x - rotated.cols / 2, center.y - rotated.rows / 2, rotated.cols, rotated.rows);
  const cv::Rect clipped = wanted & cv::Rect(0, 0, img.cols, img.rows);
  if (clipped.area() == 0) return;
  rotated(cv::Rect(clipped.x - wanted.x, clipped.y - wanted.y, clipped.width, clipped.height)).copyTo(img(clipped));
}

struct Bounds {
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
};

/// [lo, hi] widened by a margin so lines do not run on the frame; a flat range gets a width.
void pad_range(double& lo, double& hi) {
  if (!(hi > lo)) {
    const double half = std::max(0.5, std::abs(lo) * 0.05);
    lo -= half;
    hi += half;
    return;
  }
  const double margin = 0.04 * (hi - lo);
  lo -= margin;
  hi += margin;
}

/// Each axis over its own finite values: a series whose y are all NaN (no data yet, e.g. drift
/// lengths the path cannot hold) still spans its x range.
Bounds data_bounds(const PlotPanel& panel) {
  const double inf = std::numeric_limits<double>::infinity();
  Bounds b{inf, -inf, inf, -inf};
  for (const PlotSeries& s : panel.series)
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (std::isfinite(s.x[i])) {
        b.x0 = std::min(b.x0, s.x[i]);
        b.x1 = std::max(b.x1, s.x[i]);
      }
      if (std::isfinite(s.y[i])) {
        b.y0 = std::min(b.y0, s.y[i]);
        b.y1 = std::max(b.y1, s.y[i]);
      }
    }
  if (b.x0 > b.x1) {
    b.x0 = 0;
    b.x1 = 1;
  }
  if (b.y0 > b.y1) {
    b.y0 = 0;
    b.y1 = 1;
  }
  pad_range(b.x0, b.x1);
  pad_range(b.y0, b.y1);
  return b;
}

/// Widens the narrower range about its centre so one unit has the same length in px on both axes.
void make_equal_aspect(Bounds& b, const cv::Rect& area) {
  const double units_per_px = std::max((b.x1 - b.x0) / area.width, (b.y1 - b.y0) / area.height);
  const double cx = 0.5 * (b.x0 + b.x1), cy = 0.5 * (b.y0 + b.y1);
  b.x0 = cx - 0.5 * units_per_px * area.width;
  b.x1 = cx + 0.5 * units_per_px * area.width;
  b.y0 = cy - 0.5 * units_per_px * area.height;
  b.y1 = cy + 0.5 * units_per_px * area.height;
}

struct Mapper {
  Bounds b;
  cv::Rect area;
  cv::Point2d px(double x, double y) const {
    return {area.x + (x - b.x0) / (b.x1 - b.x0) * area.width, area.y + area.height - (y - b.y0) / (b.y1 - b.y0) * area.height};
  }
  static cv::Point fixed(const cv::Point2d& p) {  // for cv::line with kLineShift fractional bits
    return {static_cast<int>(std::lround(p.x * (1 << kLineShift))), static_cast<int>(std::lround(p.y * (1 << kLineShift)))};
  }
};

/// Enough digits to tell neighbouring ticks apart: decimals from the step, or significant
/// digits from magnitude / step when fixed notation would get too long.
std::string tick_label(double v, double step) {
  char buf[40];
  if (std::abs(v) < step * 1e-6) v = 0;  // never "-0"
  const int decimals = static_cast<int>(-std::floor(std::log10(step) + 1e-9));
  if (std::abs(v) < 1e6 && decimals <= 5) {
    std::snprintf(buf, sizeof(buf), "%.*f", std::max(0, decimals), v);
  } else {
    const double magnitude = std::max(std::abs(v), step);
    const int digits = std::clamp(static_cast<int>(std::floor(std::log10(magnitude)) + decimals) + 1, 1, 15);
    std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
  }
  return buf;
}

double tick_step(const std::vector<double>& ticks) { return ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0; }

void draw_axes(cv::Mat& img, const Mapper& m, const PlotPanel& panel, const std::vector<double>& xt, const std::vector<double>& yt) {
  const cv::Rect& a = m.area;
  for (double x : xt) {
    const int px = static_cast<int>(std::lround(m.px(x, 0).x));
    cv::line(img, {px, a.y}, {px, a.y + a.height}, kGrid, 1);
    cv::line(img, {px, a.y + a.height}, {px, a.y + a.height + 5}, kBlack, 1);
    const std::string label = tick_label(x, tick_step(xt));
    const cv::Size s = text_size(label, kTickScale);
    put_text(img, label, {px - s.width / 2, a.y + a.height + 8 + s.height}, kTickScale, kBlack);
  }
  for (double y : yt) {
    const int py = static_cast<int>(std::lround(m.px(0, y).y));
    cv::line(img, {a.x, py}, {a.x + a.width, py}, kGrid, 1);
    cv::line(img, {a.x - 5, py}, {a.x, py}, kBlack, 1);
    const std::string label = tick_label(y, tick_step(yt));
    const cv::Size s = text_size(label, kTickScale);
    put_text(img, label, {a.x - 8 - s.width, py + s.height / 2}, kTickScale, kBlack);
  }
  cv::rectangle(img, a, kBlack, 1);
  const cv::Size xs = text_size(panel.x_label, kLabelScale);
  put_text(img, panel.x_label, {a.x + a.width / 2 - xs.width / 2, img.rows - 8}, kLabelScale, kBlack);
  put_vertical_text(img, panel.y_label, {12, a.y + a.height / 2}, kLabelScale, a.height);
}

void draw_series(cv::Mat& img, const Mapper& m, const PlotSeries& s) {
  const size_t n = std::min(s.x.size(), s.y.size());
  const bool line = s.style != SeriesStyle::Markers, markers = s.style != SeriesStyle::Line;
  cv::Mat clip = img(m.area);  // drawing in the plot area only (equal-aspect views can cut data)
  const cv::Point2d origin(m.area.x, m.area.y);
  bool have_prev = false;
  cv::Point2d prev;
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
      have_prev = false;
      continue;
    }
    const cv::Point2d p = m.px(s.x[i], s.y[i]) - origin;
    if (line && have_prev) cv::line(clip, Mapper::fixed(prev), Mapper::fixed(p), s.color, s.thickness, cv::LINE_AA, kLineShift);
    if (markers) cv::circle(clip, Mapper::fixed(p), (s.thickness + 2) << kLineShift, s.color, cv::FILLED, cv::LINE_AA, kLineShift);
    prev = p;
    have_prev = true;
  }
}

/// Points of the panel inside `r` (to put the legend where it hides the least data).
size_t points_inside(const PlotPanel& panel, const Mapper& m, const cv::Rect& r) {
  size_t count = 0;
  for (const PlotSeries& s : panel.series)
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]) && r.contains(cv::Point(m.px(s.x[i], s.y[i])))) ++count;
  return count;
}

void draw_legend(cv::Mat& img, const Mapper& m, const PlotPanel& panel) {
  std::vector<const PlotSeries*> entries;
  int text_w = 0;
  for (const PlotSeries& s : panel.series)
    if (!s.name.empty()) {
      entries.push_back(&s);
      text_w = std::max(text_w, text_size(s.name, kTickScale).width);
    }
  if (entries.empty()) return;
  constexpr int kRow_px = 20, kSwatch_px = 26, kPad_px = 8;
  const cv::Size box(kPad_px * 3 + kSwatch_px + text_w, kPad_px * 2 + kRow_px * static_cast<int>(entries.size()) - 4);
  const cv::Rect& a = m.area;
  const std::vector<cv::Point> corners = {{a.x + a.width - box.width - 8, a.y + 8}, {a.x + 8, a.y + 8},
                                          {a.x + a.width - box.width - 8, a.y + a.height - box.height - 8},
                                          {a.x + 8, a.y + a.height - box.height - 8}};
  cv::Rect best(corners.front(), box);
  size_t best_count = std::numeric_limits<size_t>::max();
  for (const cv::Point& c : corners) {
    const cv::Rect r(c, box);
    if (const size_t n = points_inside(panel, m, r); n < best_count) {
      best_count = n;
      best = r;
    }
  }
  cv::Mat region = img(best & cv::Rect(0, 0, img.cols, img.rows));
  region.convertTo(region, -1, 0.15, 255 * 0.85);  // mostly opaque: data under it stays faintly visible
  cv::rectangle(img, best, cv::Scalar(120, 120, 120), 1);
  for (size_t k = 0; k < entries.size(); ++k) {
    const PlotSeries& s = *entries[k];
    const int cy = best.y + kPad_px + static_cast<int>(k) * kRow_px + 6;
    const cv::Point l0(best.x + kPad_px, cy), l1(best.x + kPad_px + kSwatch_px, cy);
    if (s.style != SeriesStyle::Markers) cv::line(img, l0, l1, s.color, std::max(2, s.thickness), cv::LINE_AA);
    if (s.style != SeriesStyle::Line) cv::circle(img, (l0 + l1) / 2, s.thickness + 2, s.color, cv::FILLED, cv::LINE_AA);
    put_text(img, s.name, {l1.x + kPad_px, cy + 5}, kTickScale, kBlack);
  }
}

int widest_tick_label_px(const std::vector<double>& ticks) {
  int w = 0;
  for (double t : ticks) w = std::max(w, text_size(tick_label(t, tick_step(ticks)), kTickScale).width);
  return w;
}

void draw_panel(cv::Mat& cell, const PlotPanel& panel) {
  const int top_px = panel.title.empty() ? 12 : 34, bottom_px = 56, right_px = 20;
  Bounds b = data_bounds(panel);
  // Tick labels decide the left margin, which decides the plot width: estimate with the raw bounds.
  const int left_px = 34 + widest_tick_label_px(nice_ticks(b.y0, b.y1, 6));
  const cv::Rect area(left_px, top_px, std::max(20, cell.cols - left_px - right_px), std::max(20, cell.rows - top_px - bottom_px));
  if (panel.equal_aspect) make_equal_aspect(b, area);
  const Mapper m{b, area};
  const int max_x_ticks = std::max(3, area.width / 90), max_y_ticks = std::max(3, area.height / 50);
  draw_axes(cell, m, panel, nice_ticks(b.x0, b.x1, max_x_ticks), nice_ticks(b.y0, b.y1, max_y_ticks));
  for (const PlotSeries& s : panel.series) draw_series(cell, m, s);
  if (!panel.note.empty())
    put_text_centered(cell, panel.note, {area.x + area.width / 2, area.y + area.height / 2}, kLabelScale, kNoteColor, area.width - 16);
  draw_legend(cell, m, panel);
  if (!panel.title.empty()) put_text_centered(cell, panel.title, {area.x + area.width / 2, 17}, kPanelTitleScale, kBlack, cell.cols - 8);
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int max_ticks) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi) || max_ticks < 2) return {lo};
  // The smallest 1/2/5 x 10^k step that gives at most max_ticks ticks inside [lo, hi].
  const double base = std::pow(10.0, std::floor(std::log10((hi - lo) / max_ticks)));
  double step = 0;
  for (double m : {1.0, 2.0, 5.0, 10.0, 20.0, 50.0}) {
    step = m * base;
    const double count = std::floor(hi / step + 1e-9) - std::ceil(lo / step - 1e-9) + 1;
    if (count <= max_ticks) break;
  }
  std::vector<double> ticks;
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (int k = 0;; ++k) {
    const double v = first + k * step;  // from the index: no accumulated rounding
    if (v > hi + step * 1e-9) break;
    ticks.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  }
  return ticks;
}

cv::Scalar series_color(size_t index) {
  // Okabe-Ito (blue, vermillion, bluish green, reddish purple, orange, sky blue, yellow) in BGR.
  static const cv::Scalar palette[] = {{178, 114, 0}, {0, 94, 213}, {115, 158, 0}, {167, 121, 204},
                                       {0, 159, 230}, {233, 180, 86}, {66, 228, 240}};
  return palette[index % (sizeof(palette) / sizeof(palette[0]))];
}

cv::Mat render_figure(const PlotFigure& figure) {
  if (figure.rows < 1 || figure.cols < 1 || figure.width_px < 200 || figure.height_px < 150)
    throw ConfigError("plot: a figure needs at least 1x1 panels and 200x150 px");
  cv::Mat img(figure.height_px, figure.width_px, CV_8UC3, kWhite);
  put_text_centered(img, figure.title, {figure.width_px / 2, kFigureTitleBand_px / 2}, kFigureTitleScale, kBlack, img.cols - 16);
  const int cell_w = figure.width_px / figure.cols, cell_h = (figure.height_px - kFigureTitleBand_px) / figure.rows;
  for (size_t k = 0; k < figure.panels.size() && k < static_cast<size_t>(figure.rows * figure.cols); ++k) {
    const int r = static_cast<int>(k) / figure.cols, c = static_cast<int>(k) % figure.cols;
    cv::Mat cell = img(cv::Rect(c * cell_w, kFigureTitleBand_px + r * cell_h, cell_w, cell_h));
    draw_panel(cell, figure.panels[k]);
  }
  return img;
}

void write_png(const cv::Mat& image, const std::string& path) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    throw InputError(path + ": cannot write PNG: " + e.what());
  }
  if (!ok) throw InputError(path + ": cannot write PNG");
}

}  // namespace lvo::eval
