#include "frame_input.hpp"

#include <limits>
#include <string>

#include "lvo/sdk/opencv.hpp"
#include "lvo/sdk/plugin.hpp"

namespace lvo::image {

namespace {

size_t bytes_per_pixel(lvo_pixel_format format) {
  switch (format) {
    case LVO_PIXEL_U8: return 1;
    case LVO_PIXEL_U16: return 2;
    case LVO_PIXEL_F32: return 4;
    default: throw lvo::sdk::InvalidInput("unknown pixel format " + std::to_string(format));
  }
}

void check_view(const lvo_image_view& view, const char* what) {
  const size_t bpp = bytes_per_pixel(view.format);
  if (view.width < 0 || view.height < 0)
    throw lvo::sdk::InvalidInput(std::string(what) + " has a negative size");
  if (view.width > 0 && view.height > 0) {
    if (!view.data) throw lvo::sdk::InvalidInput(std::string(what) + " has null data");
    if (view.stride_bytes < 0 || static_cast<size_t>(view.stride_bytes) < bpp * static_cast<size_t>(view.width))
      throw lvo::sdk::InvalidInput(std::string(what) + " stride_bytes is smaller than a row");
  }
}

}  // namespace

cv::Mat stretch_to_u8(const cv::Mat& image, const cv::Mat& mask) {
  if (image.empty()) return cv::Mat(image.size(), CV_8UC1);
  cv::Mat f;
  image.convertTo(f, CV_32F);
  const cv::Mat finite = (f == f) & (cv::abs(f) < std::numeric_limits<float>::infinity());  // NaN != NaN
  f.setTo(0, ~finite);
  const cv::Mat usable = finite & (mask != 0);
  double lo = 0, hi = 0;
  if (cv::countNonZero(usable) > 0) cv::minMaxLoc(f, &lo, &hi, nullptr, nullptr, usable);
  const double scale = hi > lo ? 255.0 / (hi - lo) : 0.0;
  cv::Mat out;
  f.convertTo(out, CV_8U, scale, -lo * scale);  // saturates outside [lo, hi]
  return out;
}

FrameImage to_frame_image(const lvo_frame_view& frame) {
  check_view(frame.image, "frame image");
  check_view(frame.mask, "frame mask");
  if (frame.mask.format != LVO_PIXEL_U8) throw lvo::sdk::InvalidInput("frame mask must be U8");
  if (frame.mask.width != frame.image.width || frame.mask.height != frame.image.height)
    throw lvo::sdk::InvalidInput("frame mask is " + std::to_string(frame.mask.width) + " x " +
                                 std::to_string(frame.mask.height) + " but the image is " +
                                 std::to_string(frame.image.width) + " x " + std::to_string(frame.image.height));
  FrameImage out;
  out.id = frame.frame_id;
  out.mask = lvo::sdk::as_mat(frame.mask);
  const cv::Mat image = lvo::sdk::as_mat(frame.image);
  out.image = image.type() == CV_8UC1 ? image : stretch_to_u8(image, out.mask);
  return out;
}

void require_same_size(const FrameImage& prev, const FrameImage& cur) {
  if (prev.image.size() != cur.image.size())
    throw lvo::sdk::InvalidInput("prev frame is " + std::to_string(prev.image.cols) + " x " +
                                 std::to_string(prev.image.rows) + " but cur is " + std::to_string(cur.image.cols) +
                                 " x " + std::to_string(cur.image.rows));
}

}  // namespace lvo::image
