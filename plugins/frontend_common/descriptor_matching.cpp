#include "descriptor_matching.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "wrap_padding.hpp"

namespace lvo::image {

namespace {

constexpr int kNoMatch = -1;

// Per prev descriptor: best and second-best cur distance; per cur descriptor: best prev. One
// pass over all pairs gives the ratio test and the mutual check together (OpenCV's BFMatcher
// would need two kNN searches), and keeps memory O(n) whatever n_features is.
struct PairScan {
  std::vector<int> best_cur, best_dist, second_dist;  // per prev
  std::vector<int> best_prev, best_prev_dist;         // per cur
};

struct Gate {
  const FeatureSet* prev;
  const FeatureSet* cur;
  double max_sq;  // <= 0: no gate
  int width;
  bool allows(size_t i, size_t j) const {
    if (max_sq <= 0) return true;
    const cv::Point2f p = prev->keypoints[i].pt, c = cur->keypoints[j].pt;
    const double dx = circular_dx(p.x, c.x, width), dy = c.y - p.y;
    return dx * dx + dy * dy <= max_sq;
  }
};

// Hamming distance of two descriptors of `words` 64-bit words (+ `tail` trailing bytes).
inline int hamming(const uint8_t* a, const uint8_t* b, size_t words, size_t tail) {
  int d = 0;
  for (size_t w = 0; w < words; ++w) {
    uint64_t x, y;
    std::memcpy(&x, a + 8 * w, 8);
    std::memcpy(&y, b + 8 * w, 8);
    d += std::popcount(x ^ y);
  }
  for (size_t t = 0; t < tail; ++t) d += std::popcount(static_cast<unsigned>(a[8 * words + t] ^ b[8 * words + t]));
  return d;
}

// Per-pair update of both directions' best candidates.
inline void consider(PairScan& s, size_t i, size_t j, int d) {
  if (d < s.best_dist[i]) {
    s.second_dist[i] = s.best_dist[i];
    s.best_dist[i] = d;
    s.best_cur[i] = static_cast<int>(j);
  } else if (d < s.second_dist[i]) {
    s.second_dist[i] = d;
  }
  if (d < s.best_prev_dist[j]) {
    s.best_prev_dist[j] = d;
    s.best_prev[j] = static_cast<int>(i);
  }
}

void reset_scan(PairScan& s, size_t n_prev, size_t n_cur) {
  const int far = std::numeric_limits<int>::max();
  s.best_cur.assign(n_prev, kNoMatch);
  s.best_dist.assign(n_prev, far);
  s.second_dist.assign(n_prev, far);
  s.best_prev.assign(n_cur, kNoMatch);
  s.best_prev_dist.assign(n_cur, far);
}

// The hot loops; built twice where possible so CPUs with POPCNT use it (the x86-64 baseline
// lacks it and std::popcount would otherwise be a bit-twiddling sequence).
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
__attribute__((target_clones("popcnt", "default")))
#endif
void scan_pairs(const cv::Mat& a, const cv::Mat& b, const Gate& gate, PairScan& s) {
  const size_t words = static_cast<size_t>(a.cols) / 8, tail = static_cast<size_t>(a.cols) % 8;
  reset_scan(s, static_cast<size_t>(a.rows), static_cast<size_t>(b.rows));
  for (int i = 0; i < a.rows; ++i) {
    const uint8_t* da = a.ptr<uint8_t>(i);
    const size_t pi = static_cast<size_t>(i);
    for (int j = 0; j < b.rows; ++j) {
      const size_t cj = static_cast<size_t>(j);
      if (!gate.allows(pi, cj)) continue;
      consider(s, pi, cj, hamming(da, b.ptr<uint8_t>(j), words, tail));
    }
  }
}

// Cur features binned in square cells of half the search radius: the window around a point
// overlaps at most 5 x 5 cells (columns wrap), i.e. little more than the window itself.
class FeatureGrid {
 public:
  FeatureGrid(const std::vector<cv::KeyPoint>& kps, int width, int height, float cell_px)
      : cell_px_(cell_px),
        cols_(std::max(1, static_cast<int>(std::ceil(static_cast<float>(width) / cell_px)))),
        rows_(std::max(1, static_cast<int>(std::ceil(static_cast<float>(height) / cell_px)))),
        start_(static_cast<size_t>(cols_ * rows_) + 1, 0) {
    std::vector<int> cell(kps.size());
    for (size_t j = 0; j < kps.size(); ++j) {
      cell[j] = cell_of(kps[j].pt.x, kps[j].pt.y);
      ++start_[static_cast<size_t>(cell[j]) + 1];
    }
    for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    std::vector<uint32_t> fill(start_.begin(), start_.end() - 1);
    index_.resize(kps.size());
    xs_.resize(kps.size());
    ys_.resize(kps.size());
    for (size_t j = 0; j < kps.size(); ++j) {
      const uint32_t slot = fill[static_cast<size_t>(cell[j])]++;
      index_[slot] = static_cast<uint32_t>(j);
      xs_[slot] = kps[j].pt.x;  // positions stored in cell order: the scans below read memory in sequence
      ys_[slot] = kps[j].pt.y;
    }
  }
  /// Calls f(j, x_j, y_j) for every feature in the cells the window [x -+ r] x [y -+ r] touches.
  template <class F>
  void for_each_near(float x, float y, float r, F&& f) const {
    const int cx0 = static_cast<int>(std::floor((x + 0.5f - r) / cell_px_));
    const int cx1 = static_cast<int>(std::floor((x + 0.5f + r) / cell_px_));
    const int cy0 = std::max(0, static_cast<int>(std::floor((y + 0.5f - r) / cell_px_)));
    const int cy1 = std::min(rows_ - 1, static_cast<int>(std::floor((y + 0.5f + r) / cell_px_)));
    const int span = std::min(cx1 - cx0 + 1, cols_);  // never visit a column of cells twice
    const int cx_first = ((cx0 % cols_) + cols_) % cols_;       // one modulo per query, not per cell
    for (int cy = cy0; cy <= cy1; ++cy)
      for (int k = 0, cx = cx_first; k < span; ++k, cx = (cx + 1 == cols_) ? 0 : cx + 1) {
        const size_t c = static_cast<size_t>(cy * cols_ + cx);
        for (uint32_t q = start_[c]; q < start_[c + 1]; ++q) f(index_[q], xs_[q], ys_[q]);
      }
  }

 private:
  int cell_of(float x, float y) const {
    const int cx = std::clamp(static_cast<int>(std::floor((x + 0.5f) / cell_px_)), 0, cols_ - 1);
    const int cy = std::clamp(static_cast<int>(std::floor((y + 0.5f) / cell_px_)), 0, rows_ - 1);
    return cy * cols_ + cx;
  }
  float cell_px_;
  int cols_, rows_;
  std::vector<uint32_t> start_, index_;
  std::vector<float> xs_, ys_;
};

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
__attribute__((target_clones("popcnt", "default")))
#endif
void scan_windows(const FeatureSet& prev, const FeatureSet& cur, const Gate& gate, const MotionPrediction& prediction,
                  float radius_px, int width, int height, PairScan& s, std::vector<cv::Point2f>& predicted) {
  const cv::Mat& a = prev.descriptors;
  const cv::Mat& b = cur.descriptors;
  const size_t words = static_cast<size_t>(a.cols) / 8, tail = static_cast<size_t>(a.cols) % 8;
  reset_scan(s, static_cast<size_t>(a.rows), static_cast<size_t>(b.rows));
  const FeatureGrid grid(cur.keypoints, width, height, std::max(1.0f, radius_px / 2));
  const float half_width = 0.5f * static_cast<float>(width), w = static_cast<float>(width);
  predicted.resize(prev.keypoints.size());
  for (size_t i = 0; i < prev.keypoints.size(); ++i) {
    const cv::Point2f q = wrap_point(prediction.predict_or_shift(prev.keypoints[i].pt), width);  // x in [-0.5, W-0.5)
    predicted[i] = q;
    const uint8_t* da = a.ptr<uint8_t>(static_cast<int>(i));
    grid.for_each_near(q.x, q.y, radius_px, [&](uint32_t j, float cx, float cy) {
      if (std::abs(cy - q.y) > radius_px) return;
      // Circular column offset (both x are wrapped into the image).
      float dx = cx - q.x;
      if (dx > half_width) dx -= w;
      if (dx < -half_width) dx += w;
      if (std::abs(dx) > radius_px) return;
      if (!gate.allows(i, j)) return;
      consider(s, i, j, hamming(da, b.ptr<uint8_t>(static_cast<int>(j)), words, tail));
    });
  }
}

std::vector<PixelMatch> select_matches(const FeatureSet& prev, const FeatureSet& cur, const MatchingConfig& config,
                                       const PairScan& s, std::vector<size_t>* prev_index = nullptr) {
  std::vector<PixelMatch> out;
  const int bits = 8 * prev.descriptors.cols;
  for (size_t i = 0; i < prev.keypoints.size(); ++i) {
    const int j = s.best_cur[i];
    if (j == kNoMatch) continue;  // nothing inside the gate
    const bool has_second = s.second_dist[i] != std::numeric_limits<int>::max();
    const double best = s.best_dist[i], second = has_second ? s.second_dist[i] : bits;
    if (config.ratio < 1.0 && has_second && !(best < config.ratio * second)) continue;
    if (config.cross_check && s.best_prev[static_cast<size_t>(j)] != static_cast<int>(i)) continue;
    PixelMatch m;
    m.prev = prev.keypoints[i].pt;
    m.cur = cur.keypoints[static_cast<size_t>(j)].pt;
    m.score = second > 0 ? static_cast<float>(std::max(0.0, 1.0 - best / second)) : 0.0f;
    out.push_back(m);
    if (prev_index) prev_index->push_back(i);
  }
  return out;
}

// Whether windowed matches confirm the prediction: true matches land close to their
// predicted positions, while matches found because a wrong prediction put the windows on
// unrelated features scatter over the windows (median offset about half the radius).
bool prediction_confirmed(const std::vector<PixelMatch>& matches, const std::vector<size_t>& prev_index,
                          const std::vector<cv::Point2f>& predicted, float radius_px, int width, int min_matches) {
  if (static_cast<int>(matches.size()) < std::max(1, min_matches)) return false;
  std::vector<float> offset(matches.size());
  for (size_t k = 0; k < matches.size(); ++k) {
    const cv::Point2f q = predicted[prev_index[k]];
    offset[k] = std::max(std::abs(circular_dx(q.x, matches[k].cur.x, width)), std::abs(matches[k].cur.y - q.y));
  }
  std::nth_element(offset.begin(), offset.begin() + static_cast<std::ptrdiff_t>(offset.size() / 2), offset.end());
  return offset[offset.size() / 2] <= radius_px / 4.0f;
}

}  // namespace

std::vector<PixelMatch> match_features(const FeatureSet& prev, const FeatureSet& cur, const MatchingConfig& config,
                                       int width, const MotionPrediction& prediction) {
  if (prev.keypoints.empty() || cur.keypoints.empty()) return {};
  CV_Assert(prev.descriptors.type() == CV_8UC1 && cur.descriptors.type() == CV_8UC1 &&
            prev.descriptors.cols == cur.descriptors.cols &&
            prev.descriptors.rows == static_cast<int>(prev.keypoints.size()) &&
            cur.descriptors.rows == static_cast<int>(cur.keypoints.size()));
  const double max_px = config.max_displacement_px;
  const Gate gate{&prev, &cur, max_px > 0 ? max_px * max_px : 0.0, width};
  PairScan s;
  if (config.search_radius_px > 0 && prediction.available() && width > 0) {
    int height = 1;
    for (const cv::KeyPoint& k : cur.keypoints) height = std::max(height, static_cast<int>(std::ceil(k.pt.y + 0.5f)));
    const float radius_px = static_cast<float>(config.search_radius_px);
    std::vector<cv::Point2f> predicted;
    std::vector<size_t> prev_index;
    scan_windows(prev, cur, gate, prediction, radius_px, width, height, s, predicted);
    std::vector<PixelMatch> windowed = select_matches(prev, cur, config, s, &prev_index);
    if (prediction_confirmed(windowed, prev_index, predicted, radius_px, width, config.min_windowed_matches))
      return windowed;
  }
  scan_pairs(prev.descriptors, cur.descriptors, gate, s);
  return select_matches(prev, cur, config, s);
}

}  // namespace lvo::image
