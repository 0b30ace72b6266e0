#pragma once
// Binary-descriptor matching between two frames: Hamming kNN with Lowe's ratio test, mutual
// (cross) check and an optional image-space displacement gate that respects the seam.
#include <vector>

#include <opencv2/core.hpp>

#include "motion_prediction.hpp"
#include "pixel_match.hpp"

namespace lvo::image {

/// Keypoints in original-image coordinates (x in [-0.5, W-0.5)) and one descriptor row each.
struct FeatureSet {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;  ///< CV_8U, keypoints.size() rows
};

struct MatchingConfig {
  double ratio = 0.8;        ///< accept if best < ratio * second best; >= 1 disables the test
  bool cross_check = true;   ///< also require prev to be cur's best match
  double max_displacement_px = 0.0;  ///< > 0: candidates farther apart (circular in x) are never considered
  /// > 0 and a motion prediction is available: a prev feature is only compared with cur
  /// features within this many pixels (per axis, circular in x) of its predicted position,
  /// found through a grid of cur features instead of a scan of all of them.
  double search_radius_px = 0.0;
  /// A windowed search is redone over all pairs (the prediction was off, e.g. after a failed
  /// step) when it keeps fewer matches than this, or when their median offset from the
  /// predicted positions exceeds a quarter of the radius (matches on a wrong prediction
  /// scatter over the windows; true ones sit at the prediction's error).
  int min_windowed_matches = 30;
};

/// Matches prev -> cur. Score = 1 - best / second best (ratio margin), or 1 - best / bits when
/// there is no second candidate. `width` is the image width (for the circular gate).
/// `prediction` (optional) enables the windowed search of config.search_radius_px; the ratio
/// test and the cross check then compare the candidates inside the windows only.
std::vector<PixelMatch> match_features(const FeatureSet& prev, const FeatureSet& cur, const MatchingConfig& config,
                                       int width, const MotionPrediction& prediction = {});

}  // namespace lvo::image
