#include "motion_prediction.hpp"

#include <cmath>

namespace lvo::image {

namespace {

double elevation_rad(const float* p) { return std::atan2(p[2], std::hypot(p[0], p[1])); }

// Mean elevation step per row of the scan, from columns where a pixel near the top and one near
// the bottom both have a return (a few columns suffice: beam angles do not depend on azimuth).
double estimate_row_pitch_rad(const float* xyz, const uint8_t* valid, int width, int height) {
  double sum = 0;
  int n = 0;
  for (int c = 0; c < width && n < 64; c += 7) {
    int top = -1, bottom = -1;
    for (int r = 0; r < height; ++r)
      if (!valid || valid[static_cast<size_t>(r) * width + c]) {
        if (top < 0) top = r;
        bottom = r;
      }
    if (top < 0 || bottom - top < height / 4) continue;
    const double d = elevation_rad(&xyz[3 * (static_cast<size_t>(top) * width + c)]) -
                     elevation_rad(&xyz[3 * (static_cast<size_t>(bottom) * width + c)]);
    if (d > 0) {
      sum += d / (bottom - top);
      ++n;
    }
  }
  return n ? sum / n : 0.0;
}

}  // namespace

MotionPrediction::MotionPrediction(const lvo_frame_view& prev, const lvo_motion_hint* hint) {
  if (!hint || !LVO_HAS_FIELD(hint, lvo_motion_hint, T_prev_cur) || !hint->has_prediction) return;
  const double* T = hint->T_prev_cur;
  for (int i = 0; i < 16; ++i)
    if (!std::isfinite(T[i])) return;
  // R_cur_prev = R_prev_cur^T.
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R_cur_prev_[3 * r + c] = T[4 * c + r];
  for (int r = 0; r < 3; ++r) t_prev_cur_[r] = T[4 * r + 3];
  width_ = prev.image.width;
  height_ = prev.image.height;
  // A point ahead moves by the yaw: azimuth_cur = azimuth_prev - yaw, and columns grow as the
  // azimuth falls, so the shift is +yaw * W / (2 pi).
  const double yaw_rad = std::atan2(T[4], T[0]);
  yaw_shift_px_ = static_cast<float>(yaw_rad * width_ / (2.0 * M_PI));
  available_ = width_ > 0 && height_ > 0;
  const lvo_scan_view* scan = LVO_HAS_FIELD(&prev, lvo_frame_view, scan) ? prev.scan : nullptr;
  if (scan && scan->xyz_m && scan->width == width_ && scan->height == height_) {
    xyz_m_ = scan->xyz_m;
    valid_ = scan->valid;
    row_pitch_rad_ = estimate_row_pitch_rad(xyz_m_, valid_, width_, height_);
    if (!(row_pitch_rad_ > 0)) xyz_m_ = nullptr;
  }
}

std::optional<cv::Point2f> MotionPrediction::predict(cv::Point2f p) const {
  if (!available_ || !xyz_m_) return std::nullopt;
  const int col = (static_cast<int>(std::lround(p.x)) % width_ + width_) % width_;
  const int row = static_cast<int>(std::lround(p.y));
  if (row < 0 || row >= height_) return std::nullopt;
  const size_t i = static_cast<size_t>(row) * width_ + col;
  if (valid_ && !valid_[i]) return std::nullopt;
  const float* q = &xyz_m_[3 * i];
  if (q[0] == 0.f && q[1] == 0.f && q[2] == 0.f) return std::nullopt;
  const double d[3] = {q[0] - t_prev_cur_[0], q[1] - t_prev_cur_[1], q[2] - t_prev_cur_[2]};
  float c[3];
  for (int r = 0; r < 3; ++r)
    c[r] = static_cast<float>(R_cur_prev_[3 * r] * d[0] + R_cur_prev_[3 * r + 1] * d[1] + R_cur_prev_[3 * r + 2] * d[2]);
  double d_az = std::atan2(c[1], c[0]) - std::atan2(q[1], q[0]);
  d_az = std::remainder(d_az, 2.0 * M_PI);
  const double d_el = elevation_rad(c) - elevation_rad(q);
  return cv::Point2f(p.x - static_cast<float>(d_az * width_ / (2.0 * M_PI)),
                     p.y - static_cast<float>(d_el / row_pitch_rad_));
}

cv::Point2f MotionPrediction::predict_or_shift(cv::Point2f p) const {
  if (const auto q = predict(p)) return *q;
  if (available_) return {p.x + yaw_shift_px_, p.y};
  return p;
}

}  // namespace lvo::image
