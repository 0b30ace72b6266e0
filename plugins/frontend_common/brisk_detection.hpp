#pragma once
// BRISK keypoint detection (cv::BRISK::detect of OpenCV 4: AGAST OAST 9-16 corners in a scale
// space of octaves and intra-octaves, 2D non-maximum suppression, sub-pixel and scale
// refinement, mask, border rule) with the same keypoints, without most of its cost. cv::BRISK
// scores each corner with a binary search (agast_cornerScore) and, while refining, rescores the
// neighbours that are not corners every time it looks at them; on LiDAR images (tens of
// thousands of corners at the default threshold) that was most of the brisk frontend's time.
// Here each layer's exact OAST 9-16 score (the largest threshold at which the pixel is a
// corner) is computed once for every pixel with SIMD, and the refinement reads it.
//
// Bit-identical, including one subtlety: cv::BRISK's non-maximum test reads a score cache that
// holds a pixel's score only if it is a corner or was looked up before (else 0), so on ties its
// result depends on the order corners are refined in. That cache is replayed exactly (same
// lookups, same order, same thresholds), so ties are decided as cv::BRISK decides them.
// brisk_detection_test checks the identity against the OpenCV it is built with (4.6 here).
//
// The one difference: angles are left at -1. cv::BRISK::detect computes orientations and
// cv::BRISK::compute computes them again from scratch, so frontends that describe with
// cv::BRISK::compute get the same angles and descriptors.
#include <vector>

#include <opencv2/core.hpp>

#include "feature_detectors.hpp"

namespace lvo::image {

/// The exact OAST 9-16 score of every pixel of `image` (CV_8U) into `scores` (CV_8U, same
/// size): the largest b in [0, 254] such that 9 contiguous pixels of the radius-3 circle are all
/// brighter than centre + b or all darker than centre - b (0 if there is none, and within 3
/// pixels of the border). A pixel is an AGAST OAST 9-16 corner at threshold t iff its score >= t.
void oast_9_16_scores(const cv::Mat& image, cv::Mat& scores);

/// The same for AGAST 5-8 (arcs of 5 on the radius-1 circle of 8; 0 within 2 pixels of the
/// border). cv::BRISK uses it at octave 0 in place of the missing layer below.
void agast_5_8_scores(const cv::Mat& image, cv::Mat& scores);

/// One layer of the BRISK scale space (the detector's working state, reused across calls).
struct BriskLayer {
  cv::Mat image;          ///< CV_8U
  cv::Mat_<uchar> score;  ///< exact OAST 9-16 score of each pixel
  cv::Mat_<uchar> cache;  ///< cv::BRISK's lazily filled score cache as it would be now
  cv::Mat_<uchar> score_5_8;  ///< AGAST 5-8 score of each pixel (layer 0 of a multi-layer space only)
  float scale = 1.0f;     ///< layer pixel x -> image pixel x * scale + offset
  float offset = 0.0f;
};

/// cv::BRISK's border for a keypoint of this size (pixels): compute() and detect() drop
/// keypoints closer than this to the image edge, where the sampling pattern would leave it.
int brisk_border_px(const BriskConfig& config, float keypoint_size);

class BriskDetector {
 public:
  /// The parameters make_brisk gives cv::BRISK.
  explicit BriskDetector(const BriskConfig& config);
  /// Keypoints of `image` (CV_8U) with centres where `mask` (CV_8U, same size, may be empty) is
  /// non-zero: cv::BRISK::create(threshold, n_octaves, pattern_scale)->detect(image, keypoints,
  /// mask) with angle -1 (see the header comment).
  void detect(const cv::Mat& image, const cv::Mat& mask, std::vector<cv::KeyPoint>& keypoints);

 private:
  BriskConfig config_;
  std::vector<int> border_px_;  // cv::BRISK's border per pattern scale index: closer keypoints are dropped
  std::vector<BriskLayer> layers_;
  std::vector<cv::Point> corners_;
};

}  // namespace lvo::image
