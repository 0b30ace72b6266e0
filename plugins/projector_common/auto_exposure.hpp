#pragma once
// Percentile auto-exposure with temporal damping, after the Ouster SDK's AutoExposure
// (FORMATS.md 5.3): stretch [lo, hi] percentiles of the valid pixels to [p_lo, 1 - p_hi], with
// the percentiles low-pass filtered across frames so consecutive images stay comparable.
#include <opencv2/core.hpp>

namespace lvo::image {

struct AutoExposureConfig {
  double lo_fraction = 0.1;  ///< fraction of samples clipped to black-ish (maps lo to lo_fraction)
  double hi_fraction = 0.1;  ///< fraction of samples clipped to white-ish (maps hi to 1 - hi_fraction)
  int update_every = 3;      ///< recompute the percentiles every this many frames
  double damping = 0.9;      ///< state = damping * state + (1 - damping) * newest percentile
  int sample_stride = 4;     ///< take every stride-th pixel (in row-major order) as a sample
  int min_samples = 100;     ///< fewer usable samples than this: keep the previous percentiles
};

class AutoExposure {
 public:
  explicit AutoExposure(const AutoExposureConfig& config = {});

  /// Maps a CV_32F image in place to [0, 1]. Statistics use pixels with mask != 0 (mask may be
  /// empty = all) and value > 0 (zero = no data, as in the SDK). With update_state = false the
  /// current state is applied unchanged (e.g. to the second return of a dual-return scan).
  void apply(cv::Mat& image, const cv::Mat& mask = cv::Mat(), bool update_state = true);

  /// Forget the damped percentiles (a new sequence starts).
  void reset();

  bool initialized() const { return initialized_; }
  double lo_state() const { return lo_state_; }  ///< damped lower percentile, input units
  double hi_state() const { return hi_state_; }  ///< damped upper percentile, input units

 private:
  bool measure_percentiles(const cv::Mat& image, const cv::Mat& mask);
  void damp_state();
  void stretch(cv::Mat& image) const;
  static void scale_by_max(cv::Mat& image, const cv::Mat& mask);

  AutoExposureConfig config_;
  bool initialized_ = false;
  int counter_ = 0;
  double lo_ = 0.0, hi_ = 0.0;              // latest measured percentiles
  double lo_state_ = 0.0, hi_state_ = 0.0;  // damped percentiles
};

}  // namespace lvo::image
