#include "grid_bucketing.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace lvo::image {

namespace {

int cell_of(cv::Point2f p, cv::Size size, int cell_px) {
  const int cols = std::max(1, (size.width + cell_px - 1) / cell_px);
  const int rows = std::max(1, (size.height + cell_px - 1) / cell_px);
  const int cx = std::clamp(static_cast<int>(std::floor((p.x + 0.5f) / static_cast<float>(cell_px))), 0, cols - 1);
  const int cy = std::clamp(static_cast<int>(std::floor((p.y + 0.5f) / static_cast<float>(cell_px))), 0, rows - 1);
  return cy * cols + cx;
}

}  // namespace

std::vector<int> bucket_select(const std::vector<cv::Point2f>& points, const std::vector<float>& responses,
                               cv::Size image_size, int cell_px, int max_count) {
  if (points.size() != responses.size()) throw std::invalid_argument("bucket_select: one response per point");
  if (cell_px < 1) throw std::invalid_argument("bucket_select: cell size must be >= 1 px");
  const size_t n = points.size();
  if (max_count <= 0 || n == 0) return {};

  // One sort by strength (ties: lower index first, deterministic). Walking that order, a
  // point's rank inside its cell (0 = the cell's strongest) is how many of its cell came
  // before; a stable counting sort by rank then gives the round-robin order: all rank-0
  // points strongest first, then all rank-1 points, ... (the same order as sorting by
  // (rank, strength), in O(n log n) with one comparison sort).
  struct Entry {
    float response;
    int index;
  };
  std::vector<Entry> by_strength(n);
  for (size_t i = 0; i < n; ++i) by_strength[i] = {responses[i], static_cast<int>(i)};
  std::sort(by_strength.begin(), by_strength.end(), [](const Entry& a, const Entry& b) {
    return a.response != b.response ? a.response > b.response : a.index < b.index;
  });
  const int cols = std::max(1, (image_size.width + cell_px - 1) / cell_px);
  const int rows = std::max(1, (image_size.height + cell_px - 1) / cell_px);
  std::vector<int> seen_in_cell(static_cast<size_t>(cols) * static_cast<size_t>(rows), 0);
  std::vector<int> rank(n);
  std::vector<int> per_rank;  // points per rank
  for (size_t k = 0; k < n; ++k) {
    const int i = by_strength[k].index;
    const int r = seen_in_cell[static_cast<size_t>(cell_of(points[static_cast<size_t>(i)], image_size, cell_px))]++;
    rank[k] = r;
    if (static_cast<size_t>(r) >= per_rank.size()) per_rank.resize(static_cast<size_t>(r) + 1, 0);
    ++per_rank[static_cast<size_t>(r)];
  }
  std::vector<size_t> start(per_rank.size() + 1, 0);
  for (size_t r = 0; r < per_rank.size(); ++r) start[r + 1] = start[r] + static_cast<size_t>(per_rank[r]);
  std::vector<int> order(n);
  for (size_t k = 0; k < n; ++k) order[start[static_cast<size_t>(rank[k])]++] = by_strength[k].index;
  order.resize(std::min(n, static_cast<size_t>(max_count)));
  return order;
}

std::vector<int> bucket_select(const std::vector<cv::KeyPoint>& keypoints, cv::Size image_size, int cell_px,
                               int max_count) {
  std::vector<cv::Point2f> points;
  std::vector<float> responses;
  points.reserve(keypoints.size());
  responses.reserve(keypoints.size());
  for (const cv::KeyPoint& k : keypoints) {
    points.push_back(k.pt);
    responses.push_back(k.response);
  }
  return bucket_select(points, responses, image_size, cell_px, max_count);
}

}  // namespace lvo::image
