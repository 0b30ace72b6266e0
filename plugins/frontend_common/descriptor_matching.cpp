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

// The hot loop; built twice where possible so CPUs with POPCNT use it (the x86-64 baseline
// lacks it and std::popcount would otherwise be a bit-twiddling sequence).
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
__attribute__((target_clones("popcnt", "default")))
#endif
void scan_pairs(const cv::Mat& a, const cv::Mat& b, const Gate& gate, PairScan& s) {
  const size_t words = static_cast<size_t>(a.cols) / 8, tail = static_cast<size_t>(a.cols) % 8;
  const int far = std::numeric_limits<int>::max();
  s.best_cur.assign(static_cast<size_t>(a.rows), kNoMatch);
  s.best_dist.assign(static_cast<size_t>(a.rows), far);
  s.second_dist.assign(static_cast<size_t>(a.rows), far);
  s.best_prev.assign(static_cast<size_t>(b.rows), kNoMatch);
  s.best_prev_dist.assign(static_cast<size_t>(b.rows), far);
  for (int i = 0; i < a.rows; ++i) {
    const uint8_t* da = a.ptr<uint8_t>(i);
    const size_t pi = static_cast<size_t>(i);
    for (int j = 0; j < b.rows; ++j) {
      const size_t cj = static_cast<size_t>(j);
      if (!gate.allows(pi, cj)) continue;
      const int d = hamming(da, b.ptr<uint8_t>(j), words, tail);
      if (d < s.best_dist[pi]) {
        s.second_dist[pi] = s.best_dist[pi];
        s.best_dist[pi] = d;
        s.best_cur[pi] = j;
      } else if (d < s.second_dist[pi]) {
        s.second_dist[pi] = d;
      }
      if (d < s.best_prev_dist[cj]) {
        s.best_prev_dist[cj] = d;
        s.best_prev[cj] = i;
      }
    }
  }
}

}  // namespace

std::vector<PixelMatch> match_features(const FeatureSet& prev, const FeatureSet& cur, const MatchingConfig& config,
                                       int width) {
  std::vector<PixelMatch> out;
  if (prev.keypoints.empty() || cur.keypoints.empty()) return out;
  CV_Assert(prev.descriptors.type() == CV_8UC1 && cur.descriptors.type() == CV_8UC1 &&
            prev.descriptors.cols == cur.descriptors.cols &&
            prev.descriptors.rows == static_cast<int>(prev.keypoints.size()) &&
            cur.descriptors.rows == static_cast<int>(cur.keypoints.size()));
  const double max_px = config.max_displacement_px;
  const Gate gate{&prev, &cur, max_px > 0 ? max_px * max_px : 0.0, width};
  PairScan s;
  scan_pairs(prev.descriptors, cur.descriptors, gate, s);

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
  }
  return out;
}

}  // namespace lvo::image
