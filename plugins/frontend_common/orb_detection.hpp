#pragma once
// ORB keypoint detection (cv::ORB::detect of OpenCV 4, HARRIS_SCORE, firstLevel 0) with the
// same result, but with FAST run only where the mask allows keypoints. The frontends detect on
// a wrap-padded image whose bands (a third of its pixels) are there only as support for the
// patches; cv::ORB runs FAST over all of it and drops the band corners afterwards. Here FAST
// runs on the mask's bounding box plus the 4 pixels its score and non-maximum suppression
// need, so the corners inside are exactly cv::ORB's, in the same order, and the rest of the
// pipeline (border filter, retainBest, Harris, orientation) is cv::ORB's own steps.
#include <vector>

#include <opencv2/core.hpp>

#include "feature_detectors.hpp"

namespace lvo::image {

/// cv::FAST(image, keypoints, threshold, true) (FAST-9 on the 16-pixel circle, non-maximum
/// suppression): the same keypoints (position, score, size 7, order), computed with SIMD scores.
void fast_corners(const cv::Mat& image, int threshold, std::vector<cv::KeyPoint>& keypoints);

class OrbDetector {
 public:
  /// The parameters make_orb gives cv::ORB (edgeThreshold = patchSize, as there).
  OrbDetector(const OrbConfig& config, int max_detections);
  /// Keypoints of `image` (CV_8U) with centres where `mask` (CV_8U, same size, may be empty) is
  /// non-zero: identical to make_orb(config, max_detections)->detect(image, keypoints, mask).
  /// With `orient` false the angles are left at -1 (describe() computes them for the keypoints kept).
  void detect(const cv::Mat& image, const cv::Mat& mask, std::vector<cv::KeyPoint>& keypoints, bool orient = true);

  /// Whether describe() can replace cv::ORB::compute for this configuration (patch sizes other
  /// than 31: cv::ORB's random test pattern; 31 uses a learnt table this class does not carry).
  bool can_describe() const { return !pattern_.empty(); }
  /// Orientation and descriptors of `keypoints`, a selection of the last detect()'s result (same
  /// image, pt and octave as it returned them, angles not needed), on the pyramid that call built:
  /// the same as setting the angles as detect() does and then
  /// make_orb(config, max_detections)->compute(image, keypoints, descriptors), which drops
  /// keypoints within the edge threshold of the border and orders them by level (stable).
  void describe(std::vector<cv::KeyPoint>& keypoints, cv::Mat& descriptors) { describe(levels_, keypoints, descriptors); }
  /// The same on a pyramid taken from an earlier detect() by take_pyramid(). Not thread safe
  /// with itself (scratch buffers), but may run while detect() runs on another image.
  void describe(const std::vector<cv::Mat>& pyramid, std::vector<cv::KeyPoint>& keypoints, cv::Mat& descriptors);
  /// The last detect()'s pyramid (level 0 is its image), handed over: the next detect() builds
  /// its levels in new buffers.
  std::vector<cv::Mat> take_pyramid() { return std::move(levels_); }

 private:
  OrbConfig config_;
  int max_detections_;
  std::vector<int> umax_;                    // half-widths of the circular orientation patch
  std::vector<cv::Mat> levels_, masks_;      // reused pyramid buffers
  std::vector<cv::KeyPoint> level_keypoints_;
  std::vector<float> scales_;                // level scales (cv::ORB's)
  std::vector<cv::Mat> blurred_;             // levels smoothed for the descriptor tests (reused)
  std::vector<cv::Point> pattern_;           // 256 pairs of test points (empty: cv::ORB describes)
  std::vector<cv::KeyPoint> by_level_;
};

}  // namespace lvo::image
