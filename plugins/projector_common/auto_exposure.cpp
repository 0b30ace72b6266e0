#include "auto_exposure.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace lvo::image {

AutoExposure::AutoExposure(const AutoExposureConfig& config) : config_(config) {
  if (config_.lo_fraction < 0 || config_.hi_fraction < 0 || config_.lo_fraction + config_.hi_fraction >= 1.0)
    throw std::invalid_argument("auto-exposure: clip fractions must be >= 0 and sum to less than 1");
  if (config_.update_every < 1 || config_.sample_stride < 1 || config_.min_samples < 1)
    throw std::invalid_argument("auto-exposure: update_every, sample_stride and min_samples must be >= 1");
  if (config_.damping < 0 || config_.damping >= 1)
    throw std::invalid_argument("auto-exposure: damping must be in [0, 1)");
}

void AutoExposure::reset() {
  initialized_ = false;
  counter_ = 0;
  lo_ = hi_ = lo_state_ = hi_state_ = 0.0;
}

void AutoExposure::apply(cv::Mat& image, const cv::Mat& mask, bool update_state) {
  CV_Assert(image.type() == CV_32FC1);
  CV_Assert(mask.empty() || (mask.type() == CV_8UC1 && mask.size() == image.size()));
  if (image.empty()) return;
  cv::patchNaNs(image, 0.0);  // NaN = no data, like zero
  if (update_state && counter_ == 0) {
    const bool measured = measure_percentiles(image, mask);
    if (measured && !initialized_) {
      lo_state_ = lo_;
      hi_state_ = hi_;
      initialized_ = true;
    }
  }
  if (!initialized_) {
    // The SDK leaves such an image untouched; we still owe the caller a [0, 1] image, so use
    // the plainest stretch there is until enough samples have been seen.
    scale_by_max(image, mask);
    return;
  }
  if (update_state) damp_state();
  stretch(image);
  if (update_state) counter_ = (counter_ + 1) % config_.update_every;
}

// lo = kl-th smallest sample with kl = floor(n * p_lo); hi = sample at sorted position
// n - 1 - floor(n * p_hi). Samples are every stride-th pixel (row-major), valid and > 0.
bool AutoExposure::measure_percentiles(const cv::Mat& image, const cv::Mat& mask) {
  std::vector<float> samples;
  samples.reserve(image.total() / static_cast<size_t>(config_.sample_stride) + 1);
  const size_t cols = static_cast<size_t>(image.cols);
  for (size_t k = 0; k < image.total(); k += static_cast<size_t>(config_.sample_stride)) {
    const int r = static_cast<int>(k / cols), c = static_cast<int>(k % cols);
    if (!mask.empty() && mask.at<uint8_t>(r, c) == 0) continue;
    const float x = image.at<float>(r, c);
    if (x > 0.0f && std::isfinite(x)) samples.push_back(x);
  }
  if (samples.size() < static_cast<size_t>(config_.min_samples)) return false;
  const size_t n = samples.size();
  const size_t kl = static_cast<size_t>(std::floor(static_cast<double>(n) * config_.lo_fraction));
  const size_t kh = static_cast<size_t>(std::floor(static_cast<double>(n) * config_.hi_fraction));
  std::nth_element(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(kl), samples.end());
  lo_ = samples[kl];
  const size_t hi_index = n - 1 - std::min(kh, n - 1);
  std::nth_element(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(hi_index), samples.end());
  hi_ = samples[hi_index];
  return true;
}

// Exponential smoothing every frame, towards the most recent measurement (SDK behaviour).
void AutoExposure::damp_state() {
  const double d = config_.damping;
  lo_state_ = d * lo_state_ + (1.0 - d) * lo_;
  hi_state_ = d * hi_state_ + (1.0 - d) * hi_;
}

// x -> (x - lo_s) * g + p_lo with g = (1 - p_lo - p_hi) / (hi_s - lo_s), unless that would lift
// zero above zero (dark scenes): then x -> x * (1 - p_hi) / hi_s keeps 0 -> 0. Finally clamp.
void AutoExposure::stretch(cv::Mat& image) const {
  const double p_lo = config_.lo_fraction, p_hi = config_.hi_fraction;
  const double g = (1.0 - p_lo - p_hi) / (hi_state_ - lo_state_);
  double scale = 0.0, offset = 0.0;
  if (!std::isfinite(g)) {
    scale = hi_state_ > 0 ? 0.5 / hi_state_ : 0.0;
  } else if (g * (0.0 - lo_state_) + p_lo <= 0.0) {
    scale = g;
    offset = p_lo - lo_state_ * g;
  } else {
    scale = hi_state_ > 0 ? (1.0 - p_hi) / hi_state_ : 0.0;
  }
  image.convertTo(image, CV_32F, scale, offset);
  cv::min(cv::max(image, 0.0), 1.0, image);
}

void AutoExposure::scale_by_max(cv::Mat& image, const cv::Mat& mask) {
  double max_value = 0.0;
  cv::minMaxLoc(image, nullptr, &max_value, nullptr, nullptr, mask);
  image.convertTo(image, CV_32F, max_value > 0 ? 1.0 / max_value : 0.0);
  cv::min(cv::max(image, 0.0), 1.0, image);
}

}  // namespace lvo::image
