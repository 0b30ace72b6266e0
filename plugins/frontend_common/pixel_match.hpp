#pragma once
// A 2D correspondence as the frontend algorithms produce it, and its conversion to the ABI.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "lvo/sdk/abi.h"

namespace lvo::image {

/// prev/cur in OpenCV pixel coordinates (pixel centres at integers), x wrapped into [-0.5, W-0.5).
struct PixelMatch {
  cv::Point2f prev;
  cv::Point2f cur;
  float score = 0.0f;  ///< larger is better, in [0, 1]
};

/// ABI convention: (0.5, 0.5) is the centre of pixel (row 0, column 0), u = column in [0, W).
lvo_correspondence_2d to_abi(const PixelMatch& m, int width);

/// Owns the ABI array a frontend hands back (valid until the instance's next call).
class CorrespondenceBuffer {
 public:
  /// Converts `matches` and points `out` at them; diagnostics (feature counts, the call's
  /// detect / match milliseconds) are written only if the host's struct_size covers them.
  void publish(const std::vector<PixelMatch>& matches, int width, uint64_t num_prev, uint64_t num_cur,
               lvo_correspondences_2d_out& out, double detect_ms = 0.0, double match_ms = 0.0);

 private:
  std::vector<lvo_correspondence_2d> data_;
};

}  // namespace lvo::image
