#pragma once
// The frontends' side of the ABI input: an lvo_frame_view checked against the contract and
// turned into the U8 image + mask the algorithms use.
#include <cstdint>

#include <opencv2/core.hpp>

#include "lvo/sdk/abi.h"

namespace lvo::image {

/// One frame as the frontend algorithms see it.
struct FrameImage {
  uint64_t id = 0;  ///< the host's frame_id: same id = same image (cache key)
  cv::Mat image;    ///< CV_8U, H x W
  cv::Mat mask;     ///< CV_8U, H x W, non-zero = usable pixel
};

/// Checks and converts a frame. U8 images are used as they are (no copy); U16 and F32 images
/// (from third-party projectors) are stretched min..max over their usable pixels to U8, since
/// ORB, BRISK, FAST and GFTT need 8-bit input. Throws InvalidInput for a contract violation:
/// negative size, null data, stride too small, unknown format, mask not U8 or of another size.
FrameImage to_frame_image(const lvo_frame_view& frame);

/// Throws InvalidInput unless prev and cur have the same size.
void require_same_size(const FrameImage& prev, const FrameImage& cur);

/// Stretch of a U16 or F32 image to U8 over the pixels where mask != 0 (non-finite values -> 0).
cv::Mat stretch_to_u8(const cv::Mat& image, const cv::Mat& mask);

}  // namespace lvo::image
