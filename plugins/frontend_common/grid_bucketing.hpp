#pragma once
// Spatial spreading of features. Detectors return their strongest responses, which cluster on
// a few high-contrast objects; a pose from clustered points is badly conditioned. Bucketing
// takes features from every grid cell in turn.
#include <vector>

#include <opencv2/core.hpp>

namespace lvo::image {

/// Indices of at most `max_count` of `points` (with their detector `responses`, larger = better)
/// chosen round-robin over square cells of `cell_px`: every cell's best first, then every cell's
/// second best, and so on; within a round the stronger response wins. Points outside
/// `image_size` fall in the nearest cell. Result is in selection order.
std::vector<int> bucket_select(const std::vector<cv::Point2f>& points, const std::vector<float>& responses,
                               cv::Size image_size, int cell_px, int max_count);

/// The same for keypoints (position pt, score response).
std::vector<int> bucket_select(const std::vector<cv::KeyPoint>& keypoints, cv::Size image_size, int cell_px,
                               int max_count);

}  // namespace lvo::image
