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

  std::vector<int> cell(n), rank(n);
  for (size_t i = 0; i < n; ++i) cell[i] = cell_of(points[i], image_size, cell_px);
  auto stronger = [&](size_t a, size_t b) {
    return responses[a] != responses[b] ? responses[a] > responses[b] : a < b;  // deterministic on ties
  };

  // Rank of every point inside its cell (0 = the cell's strongest).
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return cell[a] != cell[b] ? cell[a] < cell[b] : stronger(a, b); });
  for (size_t k = 0; k < n; ++k)
    rank[order[k]] = (k > 0 && cell[order[k]] == cell[order[k - 1]]) ? rank[order[k - 1]] + 1 : 0;

  // Round-robin: all rank-0 points (strongest first), then all rank-1 points, ...
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return rank[a] != rank[b] ? rank[a] < rank[b] : stronger(a, b); });
  const size_t kept = std::min(n, static_cast<size_t>(max_count));
  return std::vector<int>(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(kept));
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
