#include "pixel_match.hpp"

#include "wrap_padding.hpp"

namespace lvo::image {

lvo_correspondence_2d to_abi(const PixelMatch& m, int width) {
  const cv::Point2f p = wrap_point(m.prev, width), c = wrap_point(m.cur, width);
  auto column = [width](float x) {
    const float u = x + 0.5f;
    return width > 0 && u >= static_cast<float>(width) ? 0.0f : u;  // float rounding just below W
  };
  return {column(p.x), p.y + 0.5f, column(c.x), c.y + 0.5f, m.score};
}

void CorrespondenceBuffer::publish(const std::vector<PixelMatch>& matches, int width, uint64_t num_prev,
                                   uint64_t num_cur, lvo_correspondences_2d_out& out, double detect_ms,
                                   double match_ms) {
  data_.clear();
  data_.reserve(matches.size());
  for (const PixelMatch& m : matches) data_.push_back(to_abi(m, width));
  out.data = data_.empty() ? nullptr : data_.data();
  out.count = data_.size();
  if (LVO_HAS_FIELD(&out, lvo_correspondences_2d_out, num_features_prev)) out.num_features_prev = num_prev;
  if (LVO_HAS_FIELD(&out, lvo_correspondences_2d_out, num_features_cur)) out.num_features_cur = num_cur;
  if (LVO_HAS_FIELD(&out, lvo_correspondences_2d_out, detect_ms)) out.detect_ms = detect_ms;
  if (LVO_HAS_FIELD(&out, lvo_correspondences_2d_out, match_ms)) out.match_ms = match_ms;
}

}  // namespace lvo::image
