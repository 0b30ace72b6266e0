#pragma once
// From a [0, 1] float image to the U8 image the frontends detect on: gamma, quantisation and
// optional CLAHE. ORB, BRISK, FAST and GFTT in OpenCV work on 8-bit images, so U8 is the
// projectors' output format (see README design notes).
#include <opencv2/core.hpp>

namespace lvo::image {

struct ToneConfig {
  double gamma = 0.5;          ///< x -> x^gamma before quantisation (0.5 = sqrt, ouster-ros' choice)
  bool clahe = false;          ///< contrast-limited adaptive histogram equalisation after quantisation
  double clahe_clip_limit = 2.0;  ///< CLAHE clip limit (OpenCV units: multiple of the mean bin count)
  int clahe_tile_px = 32;      ///< CLAHE tile edge in pixels (tiles are square whatever the image aspect)
};

/// x in [0, 1] (CV_32F) -> round(255 * x^gamma) as CV_8U, then CLAHE if enabled.
cv::Mat tone_map_to_u8(const cv::Mat& unit_image, const ToneConfig& config);

/// CLAHE on a U8 image whose columns wrap around (column 0 follows column W-1): it runs on the
/// image extended by one tile of columns from the opposite edge on each side, so tiles at the
/// seam see their true neighbours; exactly seam-continuous when the tile count divides W.
cv::Mat clahe_wrapped(const cv::Mat& image_u8, double clip_limit, int tile_px);

}  // namespace lvo::image
