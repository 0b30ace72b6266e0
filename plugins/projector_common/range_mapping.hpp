#pragma once
// Range -> [0, 1] grey value with a fixed (frame-independent) curve. A fixed curve keeps
// consecutive range images directly comparable, so no auto-exposure state is needed.
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace lvo::image {

enum class RangeCurve {
  kLog,      ///< (ln r - ln r_min) / (ln r_max - ln r_min): equal contrast per relative depth step
  kInverse,  ///< (1/r - 1/r_max) / (1/r_min - 1/r_max): near structure gets most of the grey levels
};

/// Parses "log" / "inverse"; throws std::invalid_argument otherwise.
RangeCurve parse_range_curve(const std::string& name);

struct RangeMappingConfig {
  RangeCurve curve = RangeCurve::kLog;
  double min_range_m = 0.5;  ///< ranges below are clamped and masked out
  double max_range_m = 100.0;  ///< ranges above are clamped and masked out
};

/// Maps H x W ranges (metres, 0 = no return) to a CV_32F [0, 1] image, and ANDs `mask` (CV_8U,
/// H x W, in/out) with "range within [min, max]". Pixels without a usable range get the value
/// of max_range so that no-return regions (sky) continue the far background instead of
/// drawing an artificial edge the detectors would latch on to.
cv::Mat map_range(const float* range_m, int height, int width, const RangeMappingConfig& config, cv::Mat& mask);

}  // namespace lvo::image
