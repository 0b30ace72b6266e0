#pragma once
// Shi-Tomasi corners exactly as cv::goodFeaturesToTrack(image, corners, max, quality, min_distance,
// mask, quality_out, blockSize 3, gradientSize 3, no Harris) picks them (OpenCV 4 CPU path), in
// two halves: the response, which needs only the image (so KLT's prepare() computes it ahead, on
// the projecting thread), and the selection under a mask that changes with every call (it keeps
// new corners away from live tracks). Header-only: the selection is short and KLT's alone.
#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace lvo::image {

/// A response pixel that is the maximum of its 3x3 neighbourhood.
struct CornerCandidate {
  float val;
  int index;  ///< y * width + x: goodFeaturesToTrack's pointer order
};

/// cornerMinEigenVal of an image with its 3x3 dilation, or, computed ahead, with its local maxima
/// (non-zero, off the outer pixel ring) sorted as goodFeaturesToTrack sorts them: stronger
/// first, on a tie the later pixel first. Sorting all of them costs more than sorting those
/// above one call's threshold, so only a response made ahead (on a spare thread) has them.
struct CornerResponse {
  cv::Mat eig;        ///< CV_32F
  cv::Mat local_max;  ///< CV_32F, max of eig over each 3x3 neighbourhood (released once sorted)
  bool sorted = false;
  std::vector<CornerCandidate> candidates;  ///< when sorted
};

inline void sort_candidates(std::vector<CornerCandidate>& c) {
  std::sort(c.begin(), c.end(), [](const CornerCandidate& a, const CornerCandidate& b) {
    return a.val > b.val || (a.val == b.val && a.index > b.index);
  });
}

/// Local maxima of `r` above `threshold` where `mask` (may be empty) allows, in pixel order.
inline void collect_candidates(const CornerResponse& r, float threshold, const cv::Mat& mask, std::vector<CornerCandidate>& out) {
  const int w = r.eig.cols, h = r.eig.rows;
  for (int y = 1; y < h - 1; ++y) {
    const float* eig = r.eig.ptr<float>(y);
    const float* lm = r.local_max.ptr<float>(y);
    const uint8_t* m = mask.empty() ? nullptr : mask.ptr<uint8_t>(y);
    for (int x = 1; x < w - 1; ++x) {
      const float v = eig[x];
      if (v > threshold && v != 0 && v == lm[x] && (!m || m[x])) out.push_back({v, y * w + x});
    }
  }
}

inline CornerResponse corner_response(const cv::Mat& image, bool sort_ahead) {
  CornerResponse r;
  if (image.empty()) return r;
  cv::cornerMinEigenVal(image, r.eig, 3, 3);
  cv::dilate(r.eig, r.local_max, cv::Mat());
  if (sort_ahead) {
    collect_candidates(r, -std::numeric_limits<float>::infinity(), cv::Mat(), r.candidates);
    sort_candidates(r.candidates);
    r.local_max.release();
    r.sorted = true;
  }
  return r;
}

/// goodFeaturesToTrack's selection. It thresholds eig at quality x (max over the mask) and then
/// dilates: for a value above the threshold, being the maximum of its thresholded neighbourhood
/// is being the maximum of the raw one (neighbours zeroed were smaller), so the raw local maxima
/// above the threshold where the mask allows are its candidates (sorted ahead: cut, order kept).
inline void select_corners(const CornerResponse& r, const cv::Mat& mask, int max_corners, double quality_level,
                           double min_distance, std::vector<cv::Point2f>& corners, std::vector<float>& quality) {
  corners.clear();
  quality.clear();
  if (r.eig.empty()) return;
  double max_val = 0;
  cv::minMaxLoc(r.eig, nullptr, &max_val, nullptr, nullptr, mask);
  const float threshold = static_cast<float>(max_val * quality_level);  // cv::threshold compares in float
  const int w = r.eig.cols, h = r.eig.rows;
  std::vector<CornerCandidate> candidates;
  if (!r.sorted) {
    collect_candidates(r, threshold, mask, candidates);
    sort_candidates(candidates);
  } else {
    for (const CornerCandidate& c : r.candidates) {
      if (!(c.val > threshold)) break;  // sorted: the rest are weaker
      if (mask.empty() || mask.data[static_cast<size_t>(c.index / w) * mask.step + static_cast<size_t>(c.index % w)])
        candidates.push_back(c);
    }
  }
  auto accept = [&](int x, int y, float v) {
    corners.emplace_back(static_cast<float>(x), static_cast<float>(y));
    quality.push_back(v);
    return max_corners > 0 && static_cast<int>(corners.size()) == max_corners;
  };
  if (min_distance < 1) {
    for (const CornerCandidate& c : candidates)
      if (accept(c.index % w, c.index / w, c.val)) break;
    return;
  }
  const int cell = cvRound(min_distance);
  const int grid_w = (w + cell - 1) / cell, grid_h = (h + cell - 1) / cell;
  std::vector<std::vector<cv::Point2f>> grid(static_cast<size_t>(grid_w) * static_cast<size_t>(grid_h));
  const double min_distance_sq = min_distance * min_distance;
  for (const CornerCandidate& c : candidates) {
    const int x = c.index % w, y = c.index / w;
    const int cx = x / cell, cy = y / cell;
    bool good = true;
    for (int yy = std::max(0, cy - 1); good && yy <= std::min(grid_h - 1, cy + 1); ++yy)
      for (int xx = std::max(0, cx - 1); good && xx <= std::min(grid_w - 1, cx + 1); ++xx)
        for (const cv::Point2f& p : grid[static_cast<size_t>(yy) * static_cast<size_t>(grid_w) + static_cast<size_t>(xx)]) {
          const float dx = static_cast<float>(x) - p.x, dy = static_cast<float>(y) - p.y;
          if (dx * dx + dy * dy < min_distance_sq) {
            good = false;
            break;
          }
        }
    if (!good) continue;
    grid[static_cast<size_t>(cy) * static_cast<size_t>(grid_w) + static_cast<size_t>(cx)].emplace_back(static_cast<float>(x),
                                                                                                       static_cast<float>(y));
    if (accept(x, y, c.val)) break;
  }
}

}  // namespace lvo::image
