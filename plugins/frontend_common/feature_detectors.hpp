#pragma once
// The OpenCV detectors/descriptors behind the orb and brisk frontends, and how wide a wrap
// band each needs: the band must hold a feature's whole support at the coarsest scale, or
// features near the seam (and near the top/bottom beams) are dropped by OpenCV's border rules.
#include <opencv2/features2d.hpp>

namespace lvo::image {

struct OrbConfig {
  int fast_threshold = 10;    ///< FAST intensity threshold (grey levels)
  int n_levels = 4;           ///< pyramid levels
  double scale_factor = 1.2;  ///< pyramid decimation ratio
  int patch_size_px = 19;     ///< descriptor patch (also the edge threshold), level-0 pixels
};

struct BriskConfig {
  int threshold = 20;         ///< AGAST score threshold (grey levels)
  int n_octaves = 1;          ///< scale-space octaves (0 = single scale)
  double pattern_scale = 1.0; ///< scale of the sampling pattern
};

/// ORB detecting up to `max_detections` (before bucketing) with Harris ranking.
cv::Ptr<cv::Feature2D> make_orb(const OrbConfig& config, int max_detections);
/// Pixels of support a keypoint needs around it at the coarsest ORB level, in level-0 pixels.
int orb_band_px(const OrbConfig& config);

/// BRISK: detection by BriskDetector (cv::BRISK's keypoints, without most of its cost; see
/// brisk_detection.hpp), description by cv::BRISK.
cv::Ptr<cv::Feature2D> make_brisk(const BriskConfig& config);
/// Pixels of support a BRISK keypoint of the largest detected scale needs around it.
int brisk_band_px(const BriskConfig& config);

}  // namespace lvo::image
