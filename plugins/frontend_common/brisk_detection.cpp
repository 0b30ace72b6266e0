#include "brisk_detection.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace lvo::image {

namespace {

// cv::BRISK's constants: keypoint size at scale 1, pattern scale discretisation.
constexpr float kBasicSize = 12.0f;
constexpr unsigned kPatternScales = 64;
constexpr float kPatternScaleRange = 30.0f;

// The circles of the segment tests, in circular order (AGAST's OAST 9-16 and AGAST 5-8).
constexpr int kCircle16[16][2] = {{-3, 0}, {-3, -1}, {-2, -2}, {-1, -3}, {0, -3}, {1, -3}, {2, -2}, {3, -1},
                                  {3, 0},  {3, 1},   {2, 2},   {1, 3},   {0, 3},  {-1, 3}, {-2, 2}, {-3, 1}};
constexpr int kCircle8[8][2] = {{-1, 0}, {-1, -1}, {0, -1}, {1, -1}, {1, 0}, {1, 1}, {0, 1}, {-1, 1}};

// Segment-test scores from the circle's saturated differences d[k] = max(p_k - c, 0) (or
// c - p_k): a corner at b needs an arc of Arc pixels all with d > b, so the largest such b is
// (the best arc's smallest d) - 1, and 0 if that is negative. The arc minima are built by
// doubling (Arc - 1 is a power of two: 9 = 8 + 1, 5 = 4 + 1), for one pixel (int) or 16 (SIMD).
int min_of(int a, int b) { return std::min(a, b); }
int max_of(int a, int b) { return std::max(a, b); }
#if CV_SIMD128
cv::v_uint8x16 min_of(const cv::v_uint8x16& a, const cv::v_uint8x16& b) { return cv::v_min(a, b); }
cv::v_uint8x16 max_of(const cv::v_uint8x16& a, const cv::v_uint8x16& b) { return cv::v_max(a, b); }
#endif

template <int N, int Arc, class V>
V best_arc_min(const V (&d)[N]) {
  constexpr int kSpan = Arc - 1;
  static_assert(kSpan > 0 && (kSpan & (kSpan - 1)) == 0 && Arc <= N, "arc = power of two + 1, within the circle");
  V m[N];
  for (int k = 0; k < N; ++k) m[k] = d[k];
  for (int len = 1; len < kSpan; len *= 2) {
    V next[N];
    for (int k = 0; k < N; ++k) next[k] = min_of(m[k], m[(k + len) % N]);
    for (int k = 0; k < N; ++k) m[k] = next[k];
  }
  V best = min_of(m[0], d[kSpan % N]);
  for (int k = 1; k < N; ++k) best = max_of(best, min_of(m[k], d[(k + kSpan) % N]));
  return best;
}

template <int N, int Arc>
void segment_scores(const cv::Mat& image, const int (&circle)[N][2], int border_px, cv::Mat& scores) {
  CV_Assert(image.type() == CV_8UC1);
  scores.create(image.size(), CV_8UC1);
  scores.setTo(0);
  if (image.cols <= 2 * border_px || image.rows <= 2 * border_px) return;
  const int step = static_cast<int>(image.step1());
  int offsets[N];
  for (int k = 0; k < N; ++k) offsets[k] = circle[k][0] + circle[k][1] * step;
  const int x_end = image.cols - border_px;
  for (int y = border_px; y < image.rows - border_px; ++y) {
    const uchar* row = image.ptr<uchar>(y);
    uchar* out = scores.ptr<uchar>(y);
    int x = border_px;
#if CV_SIMD128
    const cv::v_uint8x16 one = cv::v_setall_u8(1);
    for (; x + 16 <= x_end; x += 16) {
      const cv::v_uint8x16 c = cv::v_load(row + x);
      cv::v_uint8x16 bright[N], dark[N];
      for (int k = 0; k < N; ++k) {
        const cv::v_uint8x16 p = cv::v_load(row + x + offsets[k]);
        bright[k] = p - c;  // saturating
        dark[k] = c - p;
      }
      cv::v_store(out + x, cv::v_max(best_arc_min<N, Arc>(bright), best_arc_min<N, Arc>(dark)) - one);
    }
#endif
    for (; x < x_end; ++x) {
      const int c = row[x];
      int bright[N], dark[N];
      for (int k = 0; k < N; ++k) {
        const int p = row[x + offsets[k]];
        bright[k] = std::max(p - c, 0);
        dark[k] = std::max(c - p, 0);
      }
      out[x] = static_cast<uchar>(std::max(std::max(best_arc_min<N, Arc>(bright), best_arc_min<N, Arc>(dark)), 1) - 1);
    }
  }
}

}  // namespace

void oast_9_16_scores(const cv::Mat& image, cv::Mat& scores) { segment_scores<16, 9>(image, kCircle16, 3, scores); }

void agast_5_8_scores(const cv::Mat& image, cv::Mat& scores) { segment_scores<8, 5>(image, kCircle8, 2, scores); }

namespace {

// ---- cv::BRISK's score lookups, replaying its cache ----

// getAgastScore(int x, int y, threshold): 0 within 3 pixels of the border; a cached score > 2 is
// returned as is, anything else is (re)scored and stored (0 below the threshold).
int score_lookup(BriskLayer& l, int x, int y, int threshold) {
  if (x < 3 || y < 3 || x >= l.image.cols - 3 || y >= l.image.rows - 3) return 0;
  uchar& cached = l.cache(y, x);
  if (cached > 2) return cached;
  const int s = l.score(y, x);
  cached = static_cast<uchar>(s >= threshold ? s : 0);
  return cached;
}

// getAgastScore(float x, float y, threshold): bilinear in the 4 integer lookups (all made).
int score_lookup(BriskLayer& l, float xf, float yf, int threshold) {
  const int x = static_cast<int>(xf), y = static_cast<int>(yf);
  const float rx1 = xf - static_cast<float>(x), rx = 1.0f - rx1;
  const float ry1 = yf - static_cast<float>(y), ry = 1.0f - ry1;
  const float s00 = static_cast<float>(score_lookup(l, x, y, threshold));
  const float s10 = static_cast<float>(score_lookup(l, x + 1, y, threshold));
  const float s01 = static_cast<float>(score_lookup(l, x, y + 1, threshold));
  const float s11 = static_cast<float>(score_lookup(l, x + 1, y + 1, threshold));
  return static_cast<uchar>(rx * ry * s00 + rx1 * ry * s10 + rx * ry1 * s01 + rx1 * ry1 * s11);
}

// The 3x3 scores around (x, y), s[column][row] as cv::BRISK names them (s_0_0 = top left).
struct Patch {
  int s[3][3];
};
template <class Lookup>
Patch patch_around(int x, int y, Lookup&& lookup) {
  Patch p{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p.s[c][r] = lookup(x - 1 + c, y - 1 + r);
  return p;
}

// isMax2D: reads the cache directly (not through lookups), as cv::BRISK does.
bool is_max_2d(const BriskLayer& l, int x, int y) {
  auto at = [&](int xx, int yy) { return static_cast<int>(l.cache(yy, xx)); };
  const int center = at(x, y);
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      if ((dx || dy) && at(x + dx, y + dy) > center) return false;
  // Neighbours with the same score: the 1-2-1 smoothed score decides.
  auto smoothed = [&](int cx, int cy) {
    return 4 * at(cx, cy) + 2 * (at(cx - 1, cy) + at(cx + 1, cy) + at(cx, cy - 1) + at(cx, cy + 1)) + at(cx - 1, cy - 1) +
           at(cx + 1, cy - 1) + at(cx - 1, cy + 1) + at(cx + 1, cy + 1);
  };
  int smoothed_center = -1;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      if ((!dx && !dy) || at(x + dx, y + dy) != center) continue;
      if (smoothed_center < 0) smoothed_center = smoothed(x, y);
      if (smoothed(x + dx, y + dy) > smoothed_center) return false;
    }
  return true;
}

// subpixel2D: least-squares 2D quadratic through a 3x3 patch; its maximum inside [-1, 1]^2.
float subpixel_2d(const Patch& p, float& delta_x, float& delta_y) {
  const int s_0_0 = p.s[0][0], s_0_1 = p.s[0][1], s_0_2 = p.s[0][2];
  const int s_1_0 = p.s[1][0], s_1_1 = p.s[1][1], s_1_2 = p.s[1][2];
  const int s_2_0 = p.s[2][0], s_2_1 = p.s[2][1], s_2_2 = p.s[2][2];
  const int tmp1 = s_0_0 + s_0_2 - 2 * s_1_1 + s_2_0 + s_2_2;
  const int coeff1 = 3 * (tmp1 + s_0_1 - 2 * (s_1_0 + s_1_2) + s_2_1);
  const int coeff2 = 3 * (tmp1 - 2 * (s_0_1 + s_2_1) + s_1_0 + s_1_2);
  const int tmp2 = s_0_2 - s_2_0;
  const int tmp3 = s_0_0 + tmp2 - s_2_2;
  const int tmp4 = tmp3 - 2 * tmp2;
  const int coeff3 = -3 * (tmp3 + s_0_1 - s_2_1);
  const int coeff4 = -3 * (tmp4 + s_1_0 - s_1_2);
  const int coeff5 = (s_0_0 - s_0_2 - s_2_0 + s_2_2) * 4;
  const int coeff6 = -(s_0_0 + s_0_2 - 2 * (s_1_0 + s_0_1 + s_1_2 + s_2_1) - 5 * s_1_1 + s_2_0 + s_2_2) * 2;
  auto value = [&](float dx, float dy) {
    return (coeff1 * dx * dx + coeff2 * dy * dy + coeff3 * dx + coeff4 * dy + coeff5 * dx * dy + coeff6) / 18.0f;
  };

  const int h_det = 4 * coeff1 * coeff2 - coeff5 * coeff5;
  if (h_det == 0) {
    delta_x = delta_y = 0.0f;
    return static_cast<float>(coeff6) / 18.0f;
  }
  if (!(h_det > 0 && coeff1 < 0)) {  // no maximum inside: the best patch corner
    int best = coeff3 + coeff4 + coeff5;
    delta_x = 1.0f;
    delta_y = 1.0f;
    const int candidates[3] = {-coeff3 + coeff4 - coeff5, coeff3 - coeff4 - coeff5, -coeff3 - coeff4 + coeff5};
    const float signs[3][2] = {{-1.0f, 1.0f}, {1.0f, -1.0f}, {-1.0f, -1.0f}};
    for (int i = 0; i < 3; ++i)
      if (candidates[i] > best) {
        best = candidates[i];
        delta_x = signs[i][0];
        delta_y = signs[i][1];
      }
    return static_cast<float>(best + coeff1 + coeff2 + coeff6) / 18.0f;
  }
  delta_x = static_cast<float>(2 * coeff2 * coeff3 - coeff4 * coeff5) / static_cast<float>(-h_det);
  delta_y = static_cast<float>(2 * coeff1 * coeff4 - coeff3 * coeff5) / static_cast<float>(-h_det);
  const bool tx = delta_x > 1.0f, tx_ = !tx && delta_x < -1.0f;
  const bool ty = delta_y > 1.0f, ty_ = delta_y < -1.0f;
  if (!(tx || tx_ || ty || ty_)) return value(delta_x, delta_y);
  // Outside the patch: the better of the two boundary maxima on the violated edges.
  float dx1 = 0.0f, dy1 = 0.0f, dx2 = 0.0f, dy2 = 0.0f;
  if (tx) {
    dx1 = 1.0f;
    dy1 = std::clamp(-static_cast<float>(coeff4 + coeff5) / static_cast<float>(2 * coeff2), -1.0f, 1.0f);
  } else if (tx_) {
    dx1 = -1.0f;
    dy1 = std::clamp(-static_cast<float>(coeff4 - coeff5) / static_cast<float>(2 * coeff2), -1.0f, 1.0f);
  }
  if (ty) {
    dy2 = 1.0f;
    dx2 = std::clamp(-static_cast<float>(coeff3 + coeff5) / static_cast<float>(2 * coeff1), -1.0f, 1.0f);
  } else if (ty_) {
    dy2 = -1.0f;
    dx2 = std::clamp(-static_cast<float>(coeff3 - coeff5) / static_cast<float>(2 * coeff1), -1.0f, 1.0f);
  }
  const float max1 = value(dx1, dy1), max2 = value(dx2, dy2);
  if (max1 > max2) {
    delta_x = dx1;
    delta_y = dy1;
    return max1;
  }
  delta_x = dx2;
  delta_y = dy2;
  return max2;
}

// ---- cv::BRISK's scale-space refinement (BriskScaleSpace), same arithmetic ----

constexpr float kTwoThirds = 0.6666666666666666666666666667f;
constexpr float kFourThirds = 1.3333333333333333333333333333f;

int to_fixed_1024(float s) { return static_cast<int>(1024.0 * s + 0.5); }

// When the quadratic is not concave: the largest of the three samples (checked in cv::BRISK's
// order) and its scale.
float largest_sample(float s_05, float s0, float s05, float scale_below, float scale_above, float& max) {
  if (s0 >= s_05 && s0 >= s05) {
    max = s0;
    return 1.0f;
  }
  if (s_05 >= s0 && s_05 >= s05) {
    max = s_05;
    return scale_below;
  }
  max = s05;  // the largest, since neither of the others is
  return scale_above;
}

// Quadratic through the scores at three scales: the scale of its maximum (saturated to the
// bracket) and the maximum. refine1D (around an octave), refine1D_1 (around an intra-octave),
// refine1D_2 (around octave 0, whose lower neighbour is the AGAST 5-8 score).
float refine_1d_octave(float s_05, float s0, float s05, float& max) {
  const int i_05 = to_fixed_1024(s_05), i0 = to_fixed_1024(s0), i05 = to_fixed_1024(s05);
  const int three_a = 16 * i_05 - 24 * i0 + 8 * i05;
  if (three_a >= 0) return largest_sample(s_05, s0, s05, 0.75f, 1.5f, max);
  const int three_b = -40 * i_05 + 54 * i0 - 14 * i05;
  float ret = -static_cast<float>(three_b) / static_cast<float>(2 * three_a);
  if (ret < 0.75f)
    ret = 0.75f;
  else if (ret > 1.5f)
    ret = 1.5f;
  const int three_c = 24 * i_05 - 27 * i0 + 6 * i05;
  max = static_cast<float>(three_c) + static_cast<float>(three_a) * ret * ret + static_cast<float>(three_b) * ret;
  max /= 3072.0f;
  return ret;
}

float refine_1d_intra(float s_05, float s0, float s05, float& max) {
  const int i_05 = to_fixed_1024(s_05), i0 = to_fixed_1024(s0), i05 = to_fixed_1024(s05);
  const int two_a = 9 * i_05 - 18 * i0 + 9 * i05;
  if (two_a >= 0) return largest_sample(s_05, s0, s05, kTwoThirds, kFourThirds, max);
  const int two_b = -21 * i_05 + 36 * i0 - 15 * i05;
  float ret = -static_cast<float>(two_b) / static_cast<float>(2 * two_a);
  if (ret < kTwoThirds)
    ret = kTwoThirds;
  else if (ret > kFourThirds)
    ret = kFourThirds;
  const int two_c = 12 * i_05 - 16 * i0 + 6 * i05;
  max = static_cast<float>(two_c) + static_cast<float>(two_a) * ret * ret + static_cast<float>(two_b) * ret;
  max /= 2048.0f;
  return ret;
}

float refine_1d_octave0(float s_05, float s0, float s05, float& max) {
  const int i_05 = to_fixed_1024(s_05), i0 = to_fixed_1024(s0), i05 = to_fixed_1024(s05);
  const int a = 2 * i_05 - 4 * i0 + 2 * i05;
  if (a >= 0) return largest_sample(s_05, s0, s05, 0.7f, 1.5f, max);
  const int b = -5 * i_05 + 8 * i0 - 3 * i05;
  float ret = -static_cast<float>(b) / static_cast<float>(2 * a);
  if (ret < 0.7f)
    ret = 0.7f;
  else if (ret > 1.5f)
    ret = 1.5f;
  const int c = 3 * i_05 - 3 * i0 + i05;
  max = static_cast<float>(c) + static_cast<float>(a) * ret * ret + static_cast<float>(b) * ret;
  max /= 1024.0f;
  return ret;
}

class ScaleSpace {
 public:
  ScaleSpace(std::vector<BriskLayer>& layers, int threshold) : layers_(layers), threshold_(threshold) {}

  // BriskScaleSpace::getKeypoints for the corners of one layer, in their (row-major) order.
  void keypoints_of_layer(int i, const std::vector<cv::Point>& corners, std::vector<cv::KeyPoint>& out) {
    BriskLayer& l = layers_[static_cast<size_t>(i)];
    const int n_layers = static_cast<int>(layers_.size());
    for (const cv::Point& p : corners) {
      if (!is_max_2d(l, p.x, p.y)) continue;
      const float px = static_cast<float>(p.x), py = static_cast<float>(p.y);
      if (n_layers == 1 || i == n_layers - 1) {
        if (n_layers > 1) {
          bool ismax = false;
          float dx = 0.0f, dy = 0.0f;
          const int center = score_lookup(l, px, py, threshold_);
          max_below(i, p.x, p.y, center, ismax, dx, dy);
          if (!ismax) continue;
        }
        // cv::BRISK looks these up at float positions (each touching a 2x2 block of the cache).
        const Patch patch = patch_around(p.x, p.y, [&](int x, int y) {
          return score_lookup(l, static_cast<float>(x), static_cast<float>(y), 1);
        });
        float delta_x = 0.0f, delta_y = 0.0f;
        const float max = subpixel_2d(patch, delta_x, delta_y);
        out.emplace_back((px + delta_x) * l.scale + l.offset, (py + delta_y) * l.scale + l.offset, kBasicSize * l.scale,
                         -1.0f, max, i);
        continue;
      }
      float x = 0.0f, y = 0.0f, scale = 0.0f;
      bool ismax = false;
      const float score = refine_3d(i, p.x, p.y, x, y, scale, ismax);
      if (ismax && score > static_cast<float>(threshold_)) out.emplace_back(x, y, kBasicSize * scale, -1.0f, score, i);
    }
  }

 private:
  // getScoreMaxAbove: the maximum of the layer above over the footprint of (x_layer, y_layer);
  // not a maximum (ismax false) if any of it (but its last row) beats `threshold`.
  float max_above(int layer, int x_layer, int y_layer, int threshold, bool& ismax, float& dx, float& dy) {
    ismax = false;
    BriskLayer& above = layers_[static_cast<size_t>(layer) + 1];
    float x_1, x1, y_1, y1;
    if (layer % 2 == 0) {
      x_1 = static_cast<float>(4 * x_layer - 1 - 2) / 6.0f;
      x1 = static_cast<float>(4 * x_layer - 1 + 2) / 6.0f;
      y_1 = static_cast<float>(4 * y_layer - 1 - 2) / 6.0f;
      y1 = static_cast<float>(4 * y_layer - 1 + 2) / 6.0f;
    } else {
      x_1 = static_cast<float>(6 * x_layer - 1 - 3) / 8.0f;
      x1 = static_cast<float>(6 * x_layer - 1 + 3) / 8.0f;
      y_1 = static_cast<float>(6 * y_layer - 1 - 3) / 8.0f;
      y1 = static_cast<float>(6 * y_layer - 1 + 3) / 8.0f;
    }
    int max_x = static_cast<int>(x_1) + 1, max_y = static_cast<int>(y_1) + 1;
    auto at_f = [&](float x, float y) { return static_cast<float>(score_lookup(above, x, y, 1)); };
    auto at_i = [&](int x, int y) { return static_cast<float>(score_lookup(above, x, y, 1)); };
    const float thr = static_cast<float>(threshold);
    float maxval = at_f(x_1, y_1);
    if (maxval > thr) return 0.0f;
    for (int x = static_cast<int>(x_1) + 1; x <= static_cast<int>(x1); ++x) {
      const float v = at_f(static_cast<float>(x), y_1);
      if (v > thr) return 0.0f;
      if (v > maxval) maxval = v, max_x = x;
    }
    float v = at_f(x1, y_1);
    if (v > thr) return 0.0f;
    if (v > maxval) maxval = v, max_x = static_cast<int>(x1);
    for (int y = static_cast<int>(y_1) + 1; y <= static_cast<int>(y1); ++y) {
      v = at_f(x_1, static_cast<float>(y));
      if (v > thr) return 0.0f;
      if (v > maxval) maxval = v, max_x = static_cast<int>(x_1 + 1), max_y = y;
      for (int x = static_cast<int>(x_1) + 1; x <= static_cast<int>(x1); ++x) {
        v = at_i(x, y);
        if (v > thr) return 0.0f;
        if (v > maxval) maxval = v, max_x = x, max_y = y;
      }
      v = at_f(x1, static_cast<float>(y));
      if (v > thr) return 0.0f;
      if (v > maxval) maxval = v, max_x = static_cast<int>(x1), max_y = y;
    }
    v = at_f(x_1, y1);
    if (v > maxval) maxval = v, max_x = static_cast<int>(x_1 + 1), max_y = static_cast<int>(y1);
    for (int x = static_cast<int>(x_1) + 1; x <= static_cast<int>(x1); ++x) {
      v = at_f(static_cast<float>(x), y1);
      if (v > maxval) maxval = v, max_x = x, max_y = static_cast<int>(y1);
    }
    v = at_f(x1, y1);
    if (v > maxval) maxval = v, max_x = static_cast<int>(x1), max_y = static_cast<int>(y1);

    const Patch patch = patch_around(max_x, max_y, [&](int x, int y) { return score_lookup(above, x, y, 1); });
    float dx_1 = 0.0f, dy_1 = 0.0f;
    const float refined = subpixel_2d(patch, dx_1, dy_1);
    const float real_x = static_cast<float>(max_x) + dx_1, real_y = static_cast<float>(max_y) + dy_1;
    if (layer % 2 == 0) {
      dx = (real_x * 6.0f + 1.0f) / 4.0f - static_cast<float>(x_layer);
      dy = (real_y * 6.0f + 1.0f) / 4.0f - static_cast<float>(y_layer);
    } else {
      dx = (real_x * 8.0f + 1.0f) / 6.0f - static_cast<float>(x_layer);
      dy = (real_y * 8.0f + 1.0f) / 6.0f - static_cast<float>(y_layer);
    }
    ismax = true;
    return saturate_offset(dx, dy) ? std::max(refined, maxval) : maxval;
  }

  // getScoreMaxBelow: the same over the layer below (ties decided by the smoothed score).
  float max_below(int layer, int x_layer, int y_layer, int threshold, bool& ismax, float& dx, float& dy) {
    ismax = false;
    float x_1, x1, y_1, y1;
    if (layer % 2 == 0) {
      x_1 = static_cast<float>(8 * x_layer + 1 - 4) / 6.0f;
      x1 = static_cast<float>(8 * x_layer + 1 + 4) / 6.0f;
      y_1 = static_cast<float>(8 * y_layer + 1 - 4) / 6.0f;
      y1 = static_cast<float>(8 * y_layer + 1 + 4) / 6.0f;
    } else {
      x_1 = static_cast<float>(6 * x_layer + 1 - 3) / 4.0f;
      x1 = static_cast<float>(6 * x_layer + 1 + 3) / 4.0f;
      y_1 = static_cast<float>(6 * y_layer + 1 - 3) / 4.0f;
      y1 = static_cast<float>(6 * y_layer + 1 + 3) / 4.0f;
    }
    BriskLayer& below = layers_[static_cast<size_t>(layer) - 1];
    auto at_f = [&](float x, float y) { return static_cast<float>(score_lookup(below, x, y, 1)); };
    auto at_i = [&](int x, int y) { return score_lookup(below, x, y, 1); };
    auto smoothed = [&](int x, int y) {
      return 2 * (at_i(x - 1, y) + at_i(x + 1, y) + at_i(x, y + 1) + at_i(x, y - 1)) +
             (at_i(x + 1, y + 1) + at_i(x - 1, y + 1) + at_i(x + 1, y - 1) + at_i(x - 1, y - 1));
    };
    const float thr = static_cast<float>(threshold);
    int max_x = static_cast<int>(x_1) + 1, max_y = static_cast<int>(y_1) + 1;
    float max = at_f(x_1, y_1);
    if (max > thr) return 0.0f;
    for (int x = static_cast<int>(x_1) + 1; x <= static_cast<int>(x1); ++x) {
      const float v = at_f(static_cast<float>(x), y_1);
      if (v > thr) return 0.0f;
      if (v > max) max = v, max_x = x;
    }
    float v = at_f(x1, y_1);
    if (v > thr) return 0.0f;
    if (v > max) max = v, max_x = static_cast<int>(x1);
    for (int y = static_cast<int>(y_1) + 1; y <= static_cast<int>(y1); ++y) {
      v = at_f(x_1, static_cast<float>(y));
      if (v > thr) return 0.0f;
      if (v > max) max = v, max_x = static_cast<int>(x_1 + 1), max_y = y;
      for (int x = static_cast<int>(x_1) + 1; x <= static_cast<int>(x1); ++x) {
        v = static_cast<float>(at_i(x, y));
        if (v > thr) return 0.0f;
        if (v == max) {
          const int t1 = smoothed(x, y);
          const int t2 = smoothed(max_x, max_y);
          if (t1 > t2) max_x = x, max_y = y;
        }
        if (v > max) max = v, max_x = x, max_y = y;
      }
      v = at_f(x1, static_cast<float>(y));
      if (v > thr) return 0.0f;
      if (v > max) max = v, max_x = static_cast<int>(x1), max_y = y;
    }
    v = at_f(x_1, y1);
    if (v > max) max = v, max_x = static_cast<int>(x_1 + 1), max_y = static_cast<int>(y1);
    for (int x = static_cast<int>(x_1) + 1; x <= static_cast<int>(x1); ++x) {
      v = at_f(static_cast<float>(x), y1);
      if (v > max) max = v, max_x = x, max_y = static_cast<int>(y1);
    }
    v = at_f(x1, y1);
    if (v > max) max = v, max_x = static_cast<int>(x1), max_y = static_cast<int>(y1);

    const Patch patch = patch_around(max_x, max_y, at_i);
    float dx_1 = 0.0f, dy_1 = 0.0f;
    const float refined = subpixel_2d(patch, dx_1, dy_1);
    const float real_x = static_cast<float>(max_x) + dx_1, real_y = static_cast<float>(max_y) + dy_1;
    if (layer % 2 == 0) {  // cv::BRISK computes these two in double
      dx = static_cast<float>((real_x * 6.0 + 1.0) / 8.0) - static_cast<float>(x_layer);
      dy = static_cast<float>((real_y * 6.0 + 1.0) / 8.0) - static_cast<float>(y_layer);
    } else {
      dx = static_cast<float>((real_x * 4.0 - 1.0) / 6.0) - static_cast<float>(x_layer);
      dy = static_cast<float>((real_y * 4.0 - 1.0) / 6.0) - static_cast<float>(y_layer);
    }
    ismax = true;
    return saturate_offset(dx, dy) ? std::max(refined, max) : max;
  }

  // Clamps an offset to [-1, 1]; false if it had to.
  static bool saturate_offset(float& dx, float& dy) {
    bool inside = true;
    for (float* d : {&dx, &dy}) {
      if (*d > 1.0f) *d = 1.0f, inside = false;
      if (*d < -1.0f) *d = -1.0f, inside = false;
    }
    return inside;
  }

  // refine3D: sub-pixel position and scale of a layer's 2D maximum from the layers around it.
  float refine_3d(int layer, int x_layer, int y_layer, float& x, float& y, float& scale, bool& ismax) {
    ismax = true;
    BriskLayer& l = layers_[static_cast<size_t>(layer)];
    const int center = score_lookup(l, x_layer, y_layer, 1);
    float dx_above = 0.0f, dy_above = 0.0f;
    const float above = max_above(layer, x_layer, y_layer, center, ismax, dx_above, dy_above);
    if (!ismax) return 0.0f;

    float dx_below = 0.0f, dy_below = 0.0f, below = 0.0f;
    if (layer == 0) {  // no layer below: guess it from the AGAST 5-8 scores
      const Patch p58 = patch_around(x_layer, y_layer, [&](int xx, int yy) { return static_cast<int>(l.score_5_8(yy, xx)); });
      int max_58 = 0;
      for (const auto& column : p58.s)
        for (int s : column) max_58 = std::max(max_58, s);
      subpixel_2d(p58, dx_below, dy_below);
      below = static_cast<float>(max_58);
    } else {
      below = max_below(layer, x_layer, y_layer, center, ismax, dx_below, dy_below);
      if (!ismax) return 0.0f;
    }
    const Patch patch = patch_around(x_layer, y_layer, [&](int xx, int yy) { return score_lookup(l, xx, yy, 1); });
    float dx_layer = 0.0f, dy_layer = 0.0f;
    const float max_layer = subpixel_2d(patch, dx_layer, dy_layer);
    const float here = std::max(static_cast<float>(center), max_layer);
    const float fx = static_cast<float>(x_layer), fy = static_cast<float>(y_layer);
    float max = 0.0f;
    if (layer % 2 == 0) {
      scale = layer == 0 ? refine_1d_octave0(below, here, above, max) : refine_1d_octave(below, here, above, max);
      if (scale > 1.0f) {
        const float r0 = (1.5f - scale) / 0.5f, r1 = 1.0f - r0;
        x = (r0 * dx_layer + r1 * dx_above + fx) * l.scale + l.offset;
        y = (r0 * dy_layer + r1 * dy_above + fy) * l.scale + l.offset;
      } else if (layer == 0) {
        const float r0 = (scale - 0.5f) / 0.5f, r_1 = 1.0f - r0;
        x = r0 * dx_layer + r_1 * dx_below + fx;
        y = r0 * dy_layer + r_1 * dy_below + fy;
      } else {
        const float r0 = (scale - 0.75f) / 0.25f, r_1 = 1.0f - r0;
        x = (r0 * dx_layer + r_1 * dx_below + fx) * l.scale + l.offset;
        y = (r0 * dy_layer + r_1 * dy_below + fy) * l.scale + l.offset;
      }
    } else {
      scale = refine_1d_intra(below, here, above, max);
      if (scale > 1.0f) {
        const float r0 = 4.0f - scale * 3.0f, r1 = 1.0f - r0;
        x = (r0 * dx_layer + r1 * dx_above + fx) * l.scale + l.offset;
        y = (r0 * dy_layer + r1 * dy_above + fy) * l.scale + l.offset;
      } else {
        const float r0 = scale * 3.0f - 2.0f, r_1 = 1.0f - r0;
        x = (r0 * dx_layer + r_1 * dx_below + fx) * l.scale + l.offset;
        y = (r0 * dy_layer + r_1 * dy_below + fy) * l.scale + l.offset;
      }
    }
    scale *= l.scale;
    return max;
  }

  std::vector<BriskLayer>& layers_;
  int threshold_;
};

// cv::BRISK's pattern scale index of a keypoint of this size, and the border (pixels) its
// pattern needs at each index (generateKernel's sizeList_), with cv::BRISK's float arithmetic.
unsigned pattern_scale_index(float keypoint_size) {
  static const float log2 = 0.693147180559945f;
  static const float lb_scalerange = static_cast<float>(std::log(kPatternScaleRange) / log2);
  static const float basic_size_06 = kBasicSize * 0.6f;
  const int s = std::max(
      static_cast<int>(static_cast<float>(kPatternScales) / lb_scalerange * (std::log(keypoint_size / basic_size_06) / log2) + 0.5),
      0);
  return std::min(static_cast<unsigned>(s), kPatternScales - 1);
}

std::vector<int> pattern_borders_px(double pattern_scale) {
  const float pattern = static_cast<float>(pattern_scale);
  const double f = 0.85 * pattern;
  const float radius[5] = {static_cast<float>(f * 0.0), static_cast<float>(f * 2.9), static_cast<float>(f * 4.9),
                           static_cast<float>(f * 7.4), static_cast<float>(f * 10.8)};
  const int points[5] = {1, 10, 14, 15, 20};
  const float lb_scale = static_cast<float>(std::log(kPatternScaleRange) / std::log(2.0));
  const float lb_scale_step = lb_scale / static_cast<float>(kPatternScales);
  const float sigma_scale = 1.3f;
  std::vector<int> border(kPatternScales, 0);
  for (unsigned s = 0; s < kPatternScales; ++s) {
    const float scale = static_cast<float>(std::pow(2.0, static_cast<double>(static_cast<float>(s) * lb_scale_step)));
    for (int ring = 0; ring < 5; ++ring) {
      const float sigma = ring == 0 ? sigma_scale * scale * 0.5f
                                    : static_cast<float>(sigma_scale * scale * static_cast<double>(radius[ring]) *
                                                         std::sin(CV_PI / points[ring]));
      border[s] = std::max(border[s], cvCeil(scale * radius[ring] + sigma) + 1);
    }
  }
  return border;
}

}  // namespace

int brisk_border_px(const BriskConfig& config, float keypoint_size) {
  return pattern_borders_px(config.pattern_scale)[pattern_scale_index(keypoint_size)];
}

BriskDetector::BriskDetector(const BriskConfig& config) : config_(config), border_px_(pattern_borders_px(config.pattern_scale)) {
  if (config_.threshold < 1 || config_.n_octaves < 0 || config_.pattern_scale <= 0)
    throw std::invalid_argument("BRISK: threshold >= 1, n_octaves >= 0, pattern_scale > 0");
}

void BriskDetector::detect(const cv::Mat& image, const cv::Mat& mask, std::vector<cv::KeyPoint>& keypoints) {
  CV_Assert(image.type() == CV_8UC1 && (mask.empty() || (mask.type() == CV_8UC1 && mask.size() == image.size())));
  keypoints.clear();
  if (image.empty()) return;

  // The scale space: octaves halve, each intra-octave is 2/3 of the octave below it (area
  // averaging), layer k+2 is half of layer k.
  const size_t n_layers = config_.n_octaves == 0 ? 1 : 2 * static_cast<size_t>(config_.n_octaves);
  layers_.resize(n_layers);
  for (size_t i = 0; i < n_layers; ++i) {
    BriskLayer& l = layers_[i];
    if (i == 0) {
      l.image = image;
      l.scale = 1.0f;
      l.offset = 0.0f;
    } else {
      const BriskLayer& from = layers_[i == 1 ? 0 : i - 2];
      const bool two_thirds = i == 1;
      const cv::Size size = two_thirds ? cv::Size(2 * (from.image.cols / 3), 2 * (from.image.rows / 3))
                                       : cv::Size(from.image.cols / 2, from.image.rows / 2);
      if (size.area() == 0) {
        l.image.create(size, CV_8UC1);
      } else {
        cv::resize(from.image, l.image, size, 0, 0, cv::INTER_AREA);
      }
      l.scale = from.scale * (two_thirds ? 1.5f : 2.0f);
      l.offset = 0.5f * l.scale - 0.5f;
    }
    oast_9_16_scores(l.image, l.score);
    if (i == 0 && n_layers > 1) agast_5_8_scores(l.image, l.score_5_8);
    // cv::BRISK's cache starts with the scores of the corners (AGAST at the threshold) of
    // every layer before any is refined.
    cv::threshold(l.score, l.cache, config_.threshold - 1, 0, cv::THRESH_TOZERO);
  }

  ScaleSpace space(layers_, config_.threshold);
  for (size_t i = 0; i < n_layers; ++i) {
    const BriskLayer& l = layers_[i];
    corners_.clear();  // AGAST's order: row by row
    for (int y = 3; y < l.image.rows - 3; ++y) {
      const uchar* row = l.score.ptr<uchar>(y);
      for (int x = 3; x < l.image.cols - 3; ++x)
        if (row[x] >= config_.threshold) corners_.emplace_back(x, y);
    }
    space.keypoints_of_layer(static_cast<int>(i), corners_, keypoints);
  }

  cv::KeyPointsFilter::runByPixelsMask(keypoints, mask);
  // cv::BRISK's border rule: the keypoint's whole sampling pattern must be inside the image.
  std::erase_if(keypoints, [&](const cv::KeyPoint& k) {
    const float border = static_cast<float>(border_px_[pattern_scale_index(k.size)]);
    return k.pt.x < border || k.pt.y < border || k.pt.x >= static_cast<float>(image.cols) - border ||
           k.pt.y >= static_cast<float>(image.rows) - border;
  });
}

}  // namespace lvo::image
