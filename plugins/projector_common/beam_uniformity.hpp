#pragma once
// Per-beam "dark count" removal for near-IR images, after the Ouster SDK's
// BeamUniformityCorrector (FORMATS.md 5.4). Each beam (row) has its own offset, which shows as
// horizontal stripes in ambient images and would give the detectors row-aligned fake edges.
#include <vector>

#include <opencv2/core.hpp>

namespace lvo::image {

struct BeamUniformityConfig {
  double damping = 0.92;  ///< dark count = damping * old + (1 - damping) * newest estimate
  int update_every = 8;   ///< re-estimate every this many frames
};

/// Per-row offsets of a CV_32F H x W image: median of row-to-row differences over the columns
/// that hold data, integrated down the rows, minus its least-squares line (the global vertical
/// gradient is scene, not sensor), shifted so the smallest offset is 0. Zeros if no column has data.
std::vector<double> compute_dark_count(const cv::Mat& image);

class BeamUniformityCorrector {
 public:
  explicit BeamUniformityCorrector(const BeamUniformityConfig& config = {});

  /// Subtracts the (damped) dark count of each row from a CV_32F image in place, clamping at 0.
  void apply(cv::Mat& image, bool update_state = true);
  void reset();
  const std::vector<double>& dark_count() const { return dark_count_; }

 private:
  BeamUniformityConfig config_;
  std::vector<double> dark_count_;
  int counter_ = 0;
};

}  // namespace lvo::image
