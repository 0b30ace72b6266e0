#include "wrap_padding.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace lvo::image {

namespace {

// fmod(x, w) mapped into [0, w), exactly as `r = fmod(x, w); if (r < 0) r += w;` gives it, but
// without the libm call for x in [-w, 2w) (nearly every call): there x - w and x + w are the
// same exact values fmod produces (Sterbenz; fmod is exact).
inline double wrap_into(double x, double w) {
  if (x >= 0.0 && x < w) return x;
  if (x >= w && x < 2.0 * w) return x - w;
  if (x < 0.0 && x >= -w) return x + w;
  double r = std::fmod(x, w);
  if (r < 0) r += w;
  return r;
}

}  // namespace

cv::Point2f wrap_point(cv::Point2f p, int width) {
  if (width <= 0) return p;
  const double w = width;
  double u = wrap_into(static_cast<double>(p.x) + 0.5, w);  // pixel-edge coordinate in [0, W)
  if (u >= w) u = 0.0;  // rounding of x + w just below 0
  return {static_cast<float>(u - 0.5), p.y};
}

float circular_dx(float ax, float bx, int width) {
  double d = static_cast<double>(bx) - ax;
  if (width <= 0) return static_cast<float>(d);
  const double w = width;
  d = wrap_into(d + w / 2.0, w);
  return static_cast<float>(d - w / 2.0);
}

cv::Point2f PaddedFrame::to_original(cv::Point2f p) const {
  return wrap_point({p.x - static_cast<float>(band_x), p.y - static_cast<float>(band_y)}, width);
}

PaddedFrame pad_for_wrap(const cv::Mat& image, const cv::Mat& mask, int band_x, int band_y) {
  CV_Assert(mask.empty() || (mask.type() == CV_8UC1 && mask.size() == image.size()));
  PaddedFrame f;
  f.width = image.cols;
  f.height = image.rows;
  if (image.empty()) return f;
  f.band_x = std::clamp(band_x, 0, image.cols);
  f.band_y = std::max(band_y, 0);
  cv::Mat wrapped;
  cv::copyMakeBorder(image, wrapped, 0, 0, f.band_x, f.band_x, cv::BORDER_WRAP);
  // Above the top beam and below the bottom one there is no data to copy; mirroring keeps the
  // texture statistics so the detectors see no artificial edge at the image border.
  const int border = image.rows > 1 ? cv::BORDER_REFLECT_101 : cv::BORDER_REPLICATE;
  cv::copyMakeBorder(wrapped, f.image, f.band_y, f.band_y, 0, 0, border);
  f.pick_mask = cv::Mat::zeros(f.image.size(), CV_8UC1);
  cv::Mat centre = f.pick_mask(cv::Rect(f.band_x, f.band_y, image.cols, image.rows));
  if (mask.empty())
    centre.setTo(255);
  else
    centre.setTo(255, mask);
  return f;
}

bool usable_at(const cv::Mat& mask, cv::Point2f p) {
  if (mask.empty()) return false;
  const cv::Point2f w = wrap_point(p, mask.cols);
  const int x = std::clamp(static_cast<int>(std::lround(w.x)), 0, mask.cols - 1);
  const int y = static_cast<int>(std::lround(p.y));
  return y >= 0 && y < mask.rows && mask.at<uint8_t>(y, x) != 0;
}

cv::Mat erode_mask_wrapped(const cv::Mat& mask, int radius_px) {
  CV_Assert(mask.type() == CV_8UC1);
  if (radius_px <= 0 || mask.empty()) return mask.clone();
  const int band = std::min(radius_px, mask.cols);
  cv::Mat padded, eroded;
  cv::copyMakeBorder(mask, padded, 0, 0, band, band, cv::BORDER_WRAP);
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius_px + 1, 2 * radius_px + 1));
  // Default border value for erode is "+inf": rows beyond the top/bottom never erode the mask.
  cv::erode(padded, eroded, kernel);
  return eroded(cv::Rect(band, 0, mask.cols, mask.rows)).clone();
}

}  // namespace lvo::image
