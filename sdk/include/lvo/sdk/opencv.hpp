// Opt-in zero-copy adapters between abi.h image views and cv::Mat (plugin side only).
#pragma once

#include <opencv2/core.hpp>

#include "lvo/sdk/plugin.hpp"

namespace lvo::sdk {

/// OpenCV type of an lvo pixel format.
inline int cv_type_of(lvo_pixel_format format) {
  switch (format) {
    case LVO_PIXEL_U8: return CV_8UC1;
    case LVO_PIXEL_U16: return CV_16UC1;
    case LVO_PIXEL_F32: return CV_32FC1;
    default: throw InvalidInput("unknown pixel format " + std::to_string(format));
  }
}

/// A cv::Mat header over the view's pixels (no copy). The view's owner must outlive the Mat;
/// treat it as read-only.
inline cv::Mat as_mat(const lvo_image_view& view) {
  if (view.width < 0 || view.height < 0 || (view.width * view.height > 0 && !view.data))
    throw InvalidInput("image view with negative size or null data");
  if (view.width == 0 || view.height == 0) return cv::Mat(view.height, view.width, cv_type_of(view.format));
  return cv::Mat(view.height, view.width, cv_type_of(view.format), const_cast<void*>(view.data),
                 static_cast<size_t>(view.stride_bytes));
}

/// A view of a single-channel cv::Mat (no copy). The Mat must outlive the view.
inline lvo_image_view view_of(const cv::Mat& mat) {
  lvo_image_view v{};
  v.struct_size = sizeof(lvo_image_view);
  v.width = mat.cols;
  v.height = mat.rows;
  v.stride_bytes = static_cast<int32_t>(mat.step[0]);
  switch (mat.type()) {
    case CV_8UC1: v.format = LVO_PIXEL_U8; break;
    case CV_16UC1: v.format = LVO_PIXEL_U16; break;
    case CV_32FC1: v.format = LVO_PIXEL_F32; break;
    default: throw InvalidInput("view_of: only single-channel U8/U16/F32 images cross the ABI");
  }
  v.data = mat.data;
  return v;
}

}  // namespace lvo::sdk
