#pragma once
// Horizontal wrap-around for 360-degree scan images. Column 0 and column W-1 are neighbours, so
// every detector/tracker works on an image extended by a band of columns copied from the
// opposite side (and by mirrored rows top and bottom, where the scan really ends). Features are
// only *picked* in the original area, so each physical corner appears once; their neighbourhood
// (descriptor patch, KLT window) may reach into the bands, i.e. across the seam.
#include <opencv2/core.hpp>

namespace lvo::image {

/// x wrapped into [0, width) for OpenCV pixel coordinates (pixel centres at integers, so the
/// image spans [-0.5, width - 0.5)); y unchanged.
cv::Point2f wrap_point(cv::Point2f p, int width);

/// Signed horizontal displacement b.x - a.x taken the short way round, in [-width/2, width/2).
float circular_dx(float ax, float bx, int width);

/// An image extended for wrap-around work, and the maps between its and the original pixels.
struct PaddedFrame {
  cv::Mat image;           ///< (H + 2 band_y) x (W + 2 band_x): wrapped columns, mirrored rows
  cv::Mat pick_mask;       ///< same size, CV_8U: the given mask inside the original area, 0 in the bands
  int band_x = 0;          ///< columns added on each side (<= W)
  int band_y = 0;          ///< rows added on top and bottom
  int width = 0;           ///< W of the original image
  int height = 0;          ///< H of the original image

  cv::Point2f to_padded(cv::Point2f p) const { return {p.x + static_cast<float>(band_x), p.y + static_cast<float>(band_y)}; }
  /// Back to the original image, x wrapped into [0, W).
  cv::Point2f to_original(cv::Point2f p) const;
};

/// Pads `image` (any depth) and `mask` (CV_8U, same size, may be empty = all usable). band_x is
/// clamped to W (more would only copy the same columns twice).
PaddedFrame pad_for_wrap(const cv::Mat& image, const cv::Mat& mask, int band_x, int band_y);

/// True if the pixel containing p (OpenCV coordinates, x wrapped into the image) is non-zero in
/// `mask`; false above/below the image.
bool usable_at(const cv::Mat& mask, cv::Point2f p);

/// Erodes a CV_8U mask by `radius_px` treating columns as circular and the top/bottom image
/// edge as usable (only invalid pixels shrink the mask, not the end of the beam fan).
cv::Mat erode_mask_wrapped(const cv::Mat& mask, int radius_px);

}  // namespace lvo::image
