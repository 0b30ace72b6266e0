#include "range_projector.hpp"

namespace lvo::image {

RangeProjector::RangeProjector(const RangeProjectorConfig& config) : config_(config) {
  // Validate both curves' settings at construction (throws std::invalid_argument).
  cv::Mat probe_mask(1, 1, CV_8UC1, cv::Scalar(255));
  const float probe_range = static_cast<float>(config_.mapping.min_range_m);
  tone_map_to_u8(map_range(&probe_range, 1, 1, config_.mapping, probe_mask), config_.tone);
}

const ProjectedImage& RangeProjector::project(const lvo_scan_view& scan) {
  const cv::Size size = checked_scan_size(scan);
  const float* range = require_range(scan);
  result_.mask = valid_return_mask(scan);
  if (size.area() == 0) {
    result_.image = cv::Mat(size, CV_8UC1);
    return result_;
  }
  const cv::Mat unit = map_range(range, size.height, size.width, config_.mapping, result_.mask);
  result_.image = tone_map_to_u8(unit, config_.tone);
  return result_;
}

}  // namespace lvo::image
