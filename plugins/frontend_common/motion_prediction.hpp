#pragma once
// Where a pixel of the previous frame should appear in the current one, from the host's motion
// hint (constant velocity) and the previous scan's xyz: the pixel's 3D point is moved into the
// current sensor frame, p_cur = T_prev_cur^-1 p_prev, and its change of azimuth and elevation
// becomes a column and row displacement. Frontends use it to search a small window around the
// predicted position instead of the whole image (descriptor matching) and as the initial flow
// of Lucas-Kanade (KLT), which then needs fewer pyramid levels.
#include <optional>

#include <opencv2/core.hpp>

#include "lvo/sdk/abi.h"

namespace lvo::image {

class MotionPrediction {
 public:
  /// Nothing known: available() is false.
  MotionPrediction() = default;
  /// From the previous frame (its scan view gives xyz; may be NULL) and the host's hint (may be
  /// NULL or without prediction). Views must outlive this object.
  MotionPrediction(const lvo_frame_view& prev, const lvo_motion_hint* hint);

  bool available() const { return available_; }
  /// Predicted position in cur of prev pixel p (OpenCV coordinates, x in [-0.5, W-0.5); the
  /// result is not wrapped), or nullopt when unavailable or the pixel has no 3D point.
  std::optional<cv::Point2f> predict(cv::Point2f p_prev) const;
  /// predict(p), else p shifted by the displacement of a pure rotation (the hint's yaw) when
  /// available, else p unchanged.
  cv::Point2f predict_or_shift(cv::Point2f p_prev) const;

 private:
  bool available_ = false;
  const float* xyz_m_ = nullptr;  // prev scan, H*W*3
  const uint8_t* valid_ = nullptr;
  int width_ = 0, height_ = 0;
  double R_cur_prev_[9] = {};  // p_cur = R_cur_prev (p_prev - t_prev_cur)
  double t_prev_cur_[3] = {};
  double row_pitch_rad_ = 0;   // elevation step between adjacent rows (> 0)
  float yaw_shift_px_ = 0;     // column displacement of the hint's rotation about z
};

}  // namespace lvo::image
