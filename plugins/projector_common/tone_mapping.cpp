#include "tone_mapping.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace lvo::image {

namespace {

cv::Mat apply_gamma(const cv::Mat& unit_image, double gamma) {
  cv::Mat clamped;
  cv::min(cv::max(unit_image, 0.0), 1.0, clamped);
  if (gamma == 1.0) return clamped;
  if (gamma == 0.5) {
    cv::sqrt(clamped, clamped);  // the common case, several times faster than pow
    return clamped;
  }
  cv::pow(clamped, gamma, clamped);
  return clamped;
}

}  // namespace

cv::Mat tone_map_to_u8(const cv::Mat& unit_image, const ToneConfig& config) {
  CV_Assert(unit_image.type() == CV_32FC1);
  if (!(config.gamma > 0.0)) throw std::invalid_argument("tone mapping: gamma must be > 0");
  cv::Mat u8;
  if (unit_image.empty()) return cv::Mat(unit_image.size(), CV_8UC1);
  apply_gamma(unit_image, config.gamma).convertTo(u8, CV_8U, 255.0);
  if (config.clahe) u8 = clahe_wrapped(u8, config.clahe_clip_limit, config.clahe_tile_px);
  return u8;
}

cv::Mat clahe_wrapped(const cv::Mat& image_u8, double clip_limit, int tile_px) {
  CV_Assert(image_u8.type() == CV_8UC1);
  if (tile_px < 1) throw std::invalid_argument("CLAHE: tile size must be >= 1 px");
  if (image_u8.empty()) return image_u8.clone();
  // Columns are split into n tiles of width W/n; one tile's worth of wrapped columns is added on
  // each side. When n divides W the padded tile grid is periodic with period W, so the output is
  // continuous across the seam (a pixel and its copy on the other side get the same LUTs).
  const int tiles_x = std::max(1, static_cast<int>(std::lround(static_cast<double>(image_u8.cols) / tile_px)));
  const int tiles_y = std::max(1, static_cast<int>(std::lround(static_cast<double>(image_u8.rows) / tile_px)));
  const int band = (image_u8.cols + tiles_x - 1) / tiles_x;
  cv::Mat padded;
  cv::copyMakeBorder(image_u8, padded, 0, 0, band, band, cv::BORDER_WRAP);
  cv::Ptr<cv::CLAHE> clahe = cv::createCLAHE(clip_limit, cv::Size(tiles_x + 2, tiles_y));
  cv::Mat equalised;
  clahe->apply(padded, equalised);
  return equalised(cv::Rect(band, 0, image_u8.cols, image_u8.rows)).clone();
}

}  // namespace lvo::image
