#include "range_mapping.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lvo::image {

RangeCurve parse_range_curve(const std::string& name) {
  if (name == "log") return RangeCurve::kLog;
  if (name == "inverse") return RangeCurve::kInverse;
  throw std::invalid_argument("unknown range mapping '" + name + "' (expected log or inverse)");
}

namespace {

struct Curve {
  RangeCurve kind;
  double a = 0, b = 0;  // value = (f(r) - a) * b, f = ln or 1/x
  double operator()(double r) const { return ((kind == RangeCurve::kLog ? std::log(r) : 1.0 / r) - a) * b; }
};

Curve make_curve(const RangeMappingConfig& c) {
  if (!(c.min_range_m > 0.0) || !(c.max_range_m > c.min_range_m))
    throw std::invalid_argument("range mapping: need 0 < min_range_m < max_range_m");
  if (c.curve == RangeCurve::kLog)
    return {c.curve, std::log(c.min_range_m), 1.0 / (std::log(c.max_range_m) - std::log(c.min_range_m))};
  return {c.curve, 1.0 / c.max_range_m, 1.0 / (1.0 / c.min_range_m - 1.0 / c.max_range_m)};
}

}  // namespace

cv::Mat map_range(const float* range_m, int height, int width, const RangeMappingConfig& config, cv::Mat& mask) {
  CV_Assert(mask.type() == CV_8UC1 && mask.rows == height && mask.cols == width);
  const Curve curve = make_curve(config);
  const float far_value = static_cast<float>(curve(config.max_range_m));
  cv::Mat out(height, width, CV_32FC1);
  for (int r = 0; r < height; ++r) {
    const float* in = range_m + static_cast<ptrdiff_t>(r) * width;
    float* dst = out.ptr<float>(r);
    uint8_t* m = mask.ptr<uint8_t>(r);
    for (int c = 0; c < width; ++c) {
      const double x = in[c];
      const bool usable = std::isfinite(x) && x >= config.min_range_m && x <= config.max_range_m;
      if (!usable) m[c] = 0;
      if (!(std::isfinite(x) && x > 0.0)) {
        dst[c] = far_value;
        continue;
      }
      const double clamped = std::min(std::max(x, config.min_range_m), config.max_range_m);
      dst[c] = static_cast<float>(curve(clamped));
    }
  }
  return out;
}

}  // namespace lvo::image
