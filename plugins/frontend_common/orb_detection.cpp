#include "orb_detection.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace lvo::image {

namespace {

constexpr float kHarrisK = 0.04f;   // cv::ORB's HARRIS_K
constexpr int kHarrisBlock = 7;     // cv::ORB scores corners on 7 x 7 blocks
constexpr int kFastSupport = 4;     // FAST's circle radius 3 + 1 for the neighbours' scores in the non-maximum test

// cv::ORB's Harris measure: Sobel-like integer derivatives over a block, scaled to [0, 1] grey.
// The sums a, b, c are exact integers, so the SSE2 path (8 columns of a block row at once) gives
// the same float as the scalar one.
float harris_from_sums(int a, int b, int c) {
  float scale = (1 << 2) * kHarrisBlock * 255.0f;
  scale = 1.0f / scale;
  const float scale_sq_sq = scale * scale * scale * scale;
  return (static_cast<float>(a) * b - static_cast<float>(c) * c -
          kHarrisK * (static_cast<float>(a) + b) * (static_cast<float>(a) + b)) * scale_sq_sq;
}

[[maybe_unused]] float harris_response_scalar(const cv::Mat& img, cv::Point2f pt) {
  const int r = kHarrisBlock / 2;
  const int step = static_cast<int>(img.step1());
  const uchar* ptr0 = img.ptr<uchar>(cvRound(pt.y) - r) + (cvRound(pt.x) - r);
  int a = 0, b = 0, c = 0;
  for (int i = 0; i < kHarrisBlock; ++i)
    for (int j = 0; j < kHarrisBlock; ++j) {
      const uchar* p = ptr0 + i * step + j;
      const int ix = (p[1] - p[-1]) * 2 + (p[-step + 1] - p[-step - 1]) + (p[step + 1] - p[step - 1]);
      const int iy = (p[step] - p[-step]) * 2 + (p[step - 1] - p[-step - 1]) + (p[step + 1] - p[-step + 1]);
      a += ix * ix;
      b += iy * iy;
      c += ix * iy;
    }
  return harris_from_sums(a, b, c);
}

#if defined(__SSE2__)
// Needs 1 pixel above/below the block and 2 to the right of it (8-byte loads): keypoints are
// at least edgeThreshold (>= 5) pixels inside the level image.
float harris_response(const cv::Mat& img, cv::Point2f pt) {
  static_assert(kHarrisBlock == 7, "the SSE2 path covers 7 columns with 8 lanes");
  const int r = kHarrisBlock / 2;
  const std::ptrdiff_t step = static_cast<std::ptrdiff_t>(img.step1());
  const uchar* ptr0 = img.ptr<uchar>(cvRound(pt.y) - r) + (cvRound(pt.x) - r);
  const __m128i zero = _mm_setzero_si128();
  const __m128i lanes7 = _mm_set_epi16(0, -1, -1, -1, -1, -1, -1, -1);  // lane 7 is column 8: not in the block
  auto load = [&](const uchar* p) { return _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)), zero); };
  __m128i sa = zero, sb = zero, sc = zero;
  for (int i = 0; i < kHarrisBlock; ++i) {
    const uchar* row = ptr0 + i * step;
    const __m128i ul = load(row - step - 1), um = load(row - step), ur = load(row - step + 1);
    const __m128i ml = load(row - 1), mr = load(row + 1);
    const __m128i dl = load(row + step - 1), dm = load(row + step), dr = load(row + step + 1);
    __m128i ix = _mm_add_epi16(_mm_slli_epi16(_mm_sub_epi16(mr, ml), 1),
                               _mm_add_epi16(_mm_sub_epi16(ur, ul), _mm_sub_epi16(dr, dl)));
    __m128i iy = _mm_add_epi16(_mm_slli_epi16(_mm_sub_epi16(dm, um), 1),
                               _mm_add_epi16(_mm_sub_epi16(dl, ul), _mm_sub_epi16(dr, ur)));
    ix = _mm_and_si128(ix, lanes7);
    iy = _mm_and_si128(iy, lanes7);
    sa = _mm_add_epi32(sa, _mm_madd_epi16(ix, ix));
    sb = _mm_add_epi32(sb, _mm_madd_epi16(iy, iy));
    sc = _mm_add_epi32(sc, _mm_madd_epi16(ix, iy));
  }
  auto hsum = [](__m128i v) {
    v = _mm_add_epi32(v, _mm_shuffle_epi32(v, _MM_SHUFFLE(1, 0, 3, 2)));
    v = _mm_add_epi32(v, _mm_shuffle_epi32(v, _MM_SHUFFLE(2, 3, 0, 1)));
    return _mm_cvtsi128_si32(v);
  };
  return harris_from_sums(hsum(sa), hsum(sb), hsum(sc));
}
#else
float harris_response(const cv::Mat& img, cv::Point2f pt) { return harris_response_scalar(img, pt); }
#endif

// Intensity-centroid orientation over the circular patch (cv::ORB's IC_Angle), degrees.
float ic_angle(const cv::Mat& img, cv::Point2f pt, int half_k, const std::vector<int>& umax) {
  int m_01 = 0, m_10 = 0;
  const uchar* center = img.ptr<uchar>(cvRound(pt.y)) + cvRound(pt.x);
  for (int u = -half_k; u <= half_k; ++u) m_10 += u * center[u];
  const int step = static_cast<int>(img.step1());
  for (int v = 1; v <= half_k; ++v) {
    int v_sum = 0;
    const int d = umax[static_cast<size_t>(v)];
    for (int u = -d; u <= d; ++u) {
      const int val_plus = center[u + v * step], val_minus = center[u - v * step];
      v_sum += val_plus - val_minus;
      m_10 += u * (val_plus + val_minus);
    }
    m_01 += v * v_sum;
  }
  return cv::fastAtan2(static_cast<float>(m_01), static_cast<float>(m_10));
}

// One rotated-BRIEF descriptor (cv::ORB's computeOrbDescriptors, WTA_K 2): 256 comparisons of
// pattern point pairs rotated by the keypoint's angle, rounded to pixels of the smoothed level.
// The rotation is done in float exactly as there (products, then difference; no contraction).
#if defined(__GNUC__) && !defined(__clang__)
__attribute__((optimize("fp-contract=off")))
#endif
void describe_one(const cv::Mat& img, int cx, int cy, float angle_deg, const cv::Point* pattern, uchar* desc) {
  const float angle = angle_deg * static_cast<float>(CV_PI / 180.f);
  const float a = std::cos(angle), b = std::sin(angle);  // float, as there (sincosf)
  const uchar* center = img.ptr<uchar>(cy) + cx;
  const int step = static_cast<int>(img.step);
#if defined(__SSE2__)
  // Four points at a time: the same float products and difference per lane, and cvtps2dq rounds
  // to nearest even as cvRound's cvtss2si does.
  alignas(16) int ofs[512];
  const __m128 va = _mm_set1_ps(a), vb = _mm_set1_ps(b);
  const __m128i vstep = _mm_set1_epi32(step);
  for (int i = 0; i < 512; i += 4) {
    const __m128i xy01 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(pattern + i));      // x0 y0 x1 y1
    const __m128i xy23 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(pattern + i + 2));  // x2 y2 x3 y3
    const __m128 f01 = _mm_cvtepi32_ps(xy01), f23 = _mm_cvtepi32_ps(xy23);
    const __m128 px = _mm_shuffle_ps(f01, f23, _MM_SHUFFLE(2, 0, 2, 0));
    const __m128 py = _mm_shuffle_ps(f01, f23, _MM_SHUFFLE(3, 1, 3, 1));
    const __m128i ix = _mm_cvtps_epi32(_mm_sub_ps(_mm_mul_ps(px, va), _mm_mul_ps(py, vb)));
    const __m128i iy = _mm_cvtps_epi32(_mm_add_ps(_mm_mul_ps(px, vb), _mm_mul_ps(py, va)));
    // iy * step in 32 bits without SSE4.1's mullo: two 32 x 32 -> 64 multiplies.
    const __m128i even = _mm_mul_epu32(iy, vstep), odd = _mm_mul_epu32(_mm_srli_epi64(iy, 32), vstep);
    const __m128i prod = _mm_unpacklo_epi32(_mm_shuffle_epi32(even, _MM_SHUFFLE(0, 0, 2, 0)),
                                            _mm_shuffle_epi32(odd, _MM_SHUFFLE(0, 0, 2, 0)));
    _mm_store_si128(reinterpret_cast<__m128i*>(ofs + i), _mm_add_epi32(prod, ix));
  }
  for (int i = 0; i < 32; ++i) {
    const int* o = ofs + 16 * i;
    int val = 0;
    for (int bit = 0; bit < 8; ++bit) val |= (center[o[2 * bit]] < center[o[2 * bit + 1]]) << bit;
    desc[i] = static_cast<uchar>(val);
  }
#else
  auto value = [&](const cv::Point& p) {
    const float x = static_cast<float>(p.x) * a - static_cast<float>(p.y) * b;
    const float y = static_cast<float>(p.x) * b + static_cast<float>(p.y) * a;
    return center[cvRound(y) * step + cvRound(x)];
  };
  for (int i = 0; i < 32; ++i, pattern += 16) {
    int val = 0;
    for (int bit = 0; bit < 8; ++bit) val |= (value(pattern[2 * bit]) < value(pattern[2 * bit + 1])) << bit;
    desc[i] = static_cast<uchar>(val);
  }
#endif
}

// FAST-9 (16-pixel circle) with non-maximum suppression, exactly cv::FAST(img, kps, threshold,
// true): the same corners, scores and order. cv::FAST tests each pixel, then scores every
// candidate one at a time; in these textured images there are many, so here the score is
// computed for 32 pixels of a row at once, for every pixel. A pixel's score is the largest s + 1
// such that 9 contiguous circle pixels are all darker than centre - s - 1... i.e. with
// d_k = centre - circle_k: m = max over 9-arcs of max(min d, min -d); cv::FAST's cornerScore is
// m - 1, and the pixel is a corner iff m > threshold. min d > 0 on the winning arc, so d can be
// taken saturated to [0, 255] (a byte per pixel; the other sign gives the other polarity).
constexpr int kCircle[16][2] = {{0, 3},  {1, 3},   {2, 2},   {3, 1},   {3, 0},  {3, -1}, {2, -2}, {1, -3},
                                {0, -3}, {-1, -3}, {-2, -2}, {-3, -1}, {-3, 0}, {-3, 1}, {-2, 2}, {-1, 3}};

typedef uint8_t u8x32 __attribute__((vector_size(32)));

// Lane-wise min / max (macros: functions passing 32-byte vectors by value trip -Wpsabi).
#define LVO_VMIN(a, b) ((a) < (b) ? (a) : (b))
#define LVO_VMAX(a, b) ((a) > (b) ? (a) : (b))

// max over the 16 circular 9-arcs of the arc minimum (doubling: arcs of 2, 4, 8, then 9).
inline void best_arc(const u8x32* x, u8x32* best) {
  u8x32 m2[16], m4[16];
  for (int k = 0; k < 16; ++k) m2[k] = LVO_VMIN(x[k], x[(k + 1) & 15]);
  for (int k = 0; k < 16; ++k) m4[k] = LVO_VMIN(m2[k], m2[(k + 2) & 15]);
  u8x32 b = {};
  for (int k = 0; k < 16; ++k) {
    const u8x32 m8 = LVO_VMIN(m4[k], m4[(k + 4) & 15]);
    const u8x32 m9 = LVO_VMIN(m8, x[(k + 8) & 15]);
    b = LVO_VMAX(b, m9);
  }
  *best = b;
}

// Scores (0 = no corner) of pixels [x_begin, x_end) of a row (at least 32 of them, 3 inside it).
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void fast_scores_row(const uint8_t* row, std::ptrdiff_t step, int x_begin, int x_end, int threshold, uint8_t* out) {
  u8x32 t;
  for (int i = 0; i < 32; ++i) t[i] = static_cast<uint8_t>(threshold);
  std::ptrdiff_t offset[16];
  for (int k = 0; k < 16; ++k) offset[k] = kCircle[k][0] + kCircle[k][1] * step;
  for (int x = x_begin; x < x_end; x += 32) {
    const int x0 = std::min(x, x_end - 32);  // the last block overlaps the one before
    const uint8_t* p = row + x0;
    u8x32 c;
    std::memcpy(&c, p, 32);
    u8x32 q[4];
    for (int k = 0; k < 4; ++k) std::memcpy(&q[k], p + offset[4 * k], 32);
    // A 9-arc holds two neighbouring compass points (0, 4, 8, 12): no lane passing that is no corner.
    u8x32 any = {};
    for (int k = 0; k < 4; ++k) {
      const u8x32 a = q[k], b = q[(k + 1) & 3];
      const u8x32 hi_a = LVO_VMAX(c, a), hi_b = LVO_VMAX(c, b);
      const u8x32 da = hi_a - a, db = hi_b - b, ba = hi_a - c, bb = hi_b - c;
      const u8x32 dark = LVO_VMIN(da, db), bright = LVO_VMIN(ba, bb);
      const u8x32 both = LVO_VMAX(dark, bright);
      any = LVO_VMAX(any, both);
    }
    u8x32 result = {};
    const u8x32 above = LVO_VMAX(any, t);
    const u8x32 pass = above - t;  // > 0 where a lane passes
    uint64_t lanes[4];
    std::memcpy(lanes, &pass, 32);
    if ((lanes[0] | lanes[1] | lanes[2] | lanes[3]) != 0) {
      u8x32 dark[16], bright[16];
      for (int k = 0; k < 16; ++k) {
        u8x32 v;
        std::memcpy(&v, p + offset[k], 32);
        const u8x32 hi = LVO_VMAX(c, v);
        dark[k] = hi - v;    // centre - circle, saturated
        bright[k] = hi - c;  // circle - centre, saturated
      }
      u8x32 best_dark, best_bright;
      best_arc(dark, &best_dark);
      best_arc(bright, &best_bright);
      const u8x32 m = LVO_VMAX(best_dark, best_bright);
      result = (m > t) ? m - 1 : result;
    }
    std::memcpy(out + x0, &result, 32);
  }
}

// Local maxima (strictly above all eight neighbours) among pixels [x_begin, x_end) of a score
// row (at least 32 of them, 1 inside the row and rows above and below): 0xff in `out`, else 0.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void fast_maxima_row(const uint8_t* s, std::ptrdiff_t stride, int x_begin, int x_end, uint8_t* out) {
  for (int x = x_begin; x < x_end; x += 32) {
    const int x0 = std::min(x, x_end - 32);
    const uint8_t* p = s + x0;
    u8x32 v, n, m;
    std::memcpy(&v, p, 32);
    std::memcpy(&m, p - 1, 32);
    std::memcpy(&n, p + 1, 32);
    m = LVO_VMAX(m, n);
    for (const std::ptrdiff_t r : {-stride, stride}) {
      std::memcpy(&n, p + r - 1, 32);
      m = LVO_VMAX(m, n);
      std::memcpy(&n, p + r, 32);
      m = LVO_VMAX(m, n);
      std::memcpy(&n, p + r + 1, 32);
      m = LVO_VMAX(m, n);
    }
    const u8x32 is_max = v > m;  // 0 scores (no corner) are never above their neighbours
    std::memcpy(out + x0, &is_max, 32);
  }
}

#undef LVO_VMIN
#undef LVO_VMAX

uint8_t fast_score_scalar(const uint8_t* p, const std::ptrdiff_t* offset, int threshold) {
  int d[16], b[16];
  for (int k = 0; k < 16; ++k) {
    const int v = p[offset[k]];
    d[k] = std::max(p[0] - v, 0);
    b[k] = std::max(v - p[0], 0);
  }
  int m = 0;
  for (int k = 0; k < 16; ++k) {
    int md = 255, mb = 255;
    for (int j = 0; j < 9; ++j) {
      md = std::min(md, d[(k + j) & 15]);
      mb = std::min(mb, b[(k + j) & 15]);
    }
    m = std::max({m, md, mb});
  }
  return m > threshold ? static_cast<uint8_t>(m - 1) : 0;
}

}  // namespace

void fast_corners(const cv::Mat& img, int threshold, std::vector<cv::KeyPoint>& keypoints) {
  CV_Assert(img.type() == CV_8UC1);
  keypoints.clear();
  threshold = std::clamp(threshold, 0, 255);
  const int rows = img.rows, cols = img.cols;
  if (rows < 7 || cols < 7) return;
  // Scores of rows [3, rows - 3) and columns [3, cols - 3), 0 around them (cv::FAST scores no
  // pixel nearer the border, nor the row rows - 3 it only reads as a neighbour).
  thread_local std::vector<uint8_t> scores, maxima;
  const size_t n = static_cast<size_t>(rows) * static_cast<size_t>(cols);
  if (scores.size() < n) scores.resize(n);
  if (maxima.size() < static_cast<size_t>(cols)) maxima.resize(static_cast<size_t>(cols));
  std::memset(scores.data(), 0, 3 * static_cast<size_t>(cols));
  std::memset(scores.data() + static_cast<size_t>(rows - 3) * static_cast<size_t>(cols), 0, 3 * static_cast<size_t>(cols));
  const std::ptrdiff_t step = static_cast<std::ptrdiff_t>(img.step);
  std::ptrdiff_t offset[16];
  for (int k = 0; k < 16; ++k) offset[k] = kCircle[k][0] + kCircle[k][1] * step;
  const bool simd = cols - 6 >= 32;
  for (int y = 3; y < rows - 3; ++y) {
    uint8_t* out = scores.data() + static_cast<size_t>(y) * static_cast<size_t>(cols);
    std::memset(out, 0, 3);
    std::memset(out + cols - 3, 0, 3);
    const uint8_t* row = img.ptr<uint8_t>(y);
    if (simd) {
      fast_scores_row(row, step, 3, cols - 3, threshold, out);
    } else {
      for (int x = 3; x < cols - 3; ++x) out[x] = fast_score_scalar(row + x, offset, threshold);
    }
  }
  // Non-maximum suppression over 3 x 3 (strictly greater than all eight neighbours; pixels that
  // are no corner score 0), corners reported row by row.
  for (int y = 3; y < rows - 3; ++y) {
    const uint8_t* s = scores.data() + static_cast<size_t>(y) * static_cast<size_t>(cols);
    if (simd) {
      fast_maxima_row(s, cols, 3, cols - 3, maxima.data());
      int x = 3;
      for (; x + 8 <= cols - 3; x += 8) {
        uint64_t word;
        std::memcpy(&word, maxima.data() + x, 8);
        while (word != 0) {
          const int lane = __builtin_ctzll(word) / 8;
          word &= ~(uint64_t{0xff} << (8 * lane));
          keypoints.emplace_back(static_cast<float>(x + lane), static_cast<float>(y), 7.f, -1.f,
                                 static_cast<float>(s[x + lane]));
        }
      }
      for (; x < cols - 3; ++x)
        if (maxima[static_cast<size_t>(x)])
          keypoints.emplace_back(static_cast<float>(x), static_cast<float>(y), 7.f, -1.f, static_cast<float>(s[x]));
      continue;
    }
    const uint8_t* above = s - cols;
    const uint8_t* below = s + cols;
    for (int x = 3; x < cols - 3; ++x) {
      const uint8_t v = s[x];
      if (v == 0) continue;
      if (v > s[x - 1] && v > s[x + 1] && v > above[x - 1] && v > above[x] && v > above[x + 1] && v > below[x - 1] &&
          v > below[x] && v > below[x + 1])
        keypoints.emplace_back(static_cast<float>(x), static_cast<float>(y), 7.f, -1.f, static_cast<float>(v));
    }
  }
}

namespace {

// Keypoints are independent: with more than one OpenCV thread (lvo bench --threads 2) the
// work is split over them; the result does not depend on the split.
template <class F>
void for_each_keypoint(std::vector<cv::KeyPoint>& keypoints, F&& f) {
  const int n = static_cast<int>(keypoints.size());
  if (cv::getNumThreads() <= 1 || n < 256) {
    for (cv::KeyPoint& k : keypoints) f(k);
    return;
  }
  cv::parallel_for_(cv::Range(0, n), [&](const cv::Range& r) {
    for (int i = r.start; i < r.end; ++i) f(keypoints[static_cast<size_t>(i)]);
  }, 2);
}

// FAST over `roi`, in row order. With several OpenCV threads it runs on two horizontal bands
// that overlap by FAST's support; each band keeps the corners of its own rows, so the
// concatenation is exactly the one-call result (FAST reports corners row by row).
void fast_in_bands(const cv::Mat& img, const cv::Rect& roi, int threshold, std::vector<cv::KeyPoint>& out) {
  out.clear();
  auto run = [&](int y_begin, int y_end, std::vector<cv::KeyPoint>& kps) {  // keep corners with y in [y_begin, y_end)
    const int top = std::max(roi.y, y_begin - kFastSupport), bottom = std::min(roi.y + roi.height, y_end + kFastSupport);
    kps.clear();
    if (bottom - top < 2 * 3 + 1) return;
    fast_corners(img(cv::Rect(roi.x, top, roi.width, bottom - top)), threshold, kps);
    std::vector<cv::KeyPoint> kept;
    kept.reserve(kps.size());
    for (cv::KeyPoint& k : kps) {
      k.pt += cv::Point2f(static_cast<float>(roi.x), static_cast<float>(top));
      if (k.pt.y >= static_cast<float>(y_begin) && k.pt.y < static_cast<float>(y_end)) kept.push_back(k);
    }
    kps.swap(kept);
  };
  if (cv::getNumThreads() <= 1 || roi.height < 64) {
    run(roi.y, roi.y + roi.height, out);
    return;
  }
  const int middle = roi.y + roi.height / 2;
  std::vector<cv::KeyPoint> bands[2];
  cv::parallel_for_(cv::Range(0, 2), [&](const cv::Range& r) {
    for (int b = r.start; b < r.end; ++b)
      run(b == 0 ? roi.y : middle, b == 0 ? middle : roi.y + roi.height, bands[b]);
  }, 2);
  out = std::move(bands[0]);
  out.insert(out.end(), bands[1].begin(), bands[1].end());
}

}  // namespace

OrbDetector::OrbDetector(const OrbConfig& config, int max_detections)
    : config_(config), max_detections_(std::max(1, max_detections)) {
  // The end of each row of the circular patch, made symmetric (as cv::ORB builds it).
  const int half = config_.patch_size_px / 2;
  umax_.assign(static_cast<size_t>(half) + 2, 0);
  const int vmax = cvFloor(half * std::sqrt(2.f) / 2 + 1);
  const int vmin = cvCeil(half * std::sqrt(2.f) / 2);
  for (int v = 0; v <= vmax; ++v) umax_[static_cast<size_t>(v)] = cvRound(std::sqrt(static_cast<double>(half) * half - v * v));
  for (int v = half, v0 = 0; v >= vmin; --v) {
    while (umax_[static_cast<size_t>(v0)] == umax_[static_cast<size_t>(v0) + 1]) ++v0;
    umax_[static_cast<size_t>(v)] = v0;
    ++v0;
  }
  scales_.resize(static_cast<size_t>(std::max(1, config_.n_levels)));
  for (size_t l = 0; l < scales_.size(); ++l)
    scales_[l] = static_cast<float>(std::pow(static_cast<double>(static_cast<float>(config_.scale_factor)), static_cast<double>(l)));
  // cv::ORB's test pattern for patch sizes other than 31: 512 points drawn from a fixed seed.
  if (config_.patch_size_px != 31) {
    cv::RNG rng(0x34985739);
    pattern_.resize(512);
    for (cv::Point& p : pattern_) {
      p.x = rng.uniform(-half, half + 1);
      p.y = rng.uniform(-half, half + 1);
    }
  }
}

void OrbDetector::detect(const cv::Mat& image, const cv::Mat& mask, std::vector<cv::KeyPoint>& keypoints, bool orient) {
  CV_Assert(image.type() == CV_8UC1 && (mask.empty() || (mask.type() == CV_8UC1 && mask.size() == image.size())));
  keypoints.clear();
  if (image.empty()) return;
  const int nlevels = config_.n_levels, edge = config_.patch_size_px, half_patch = config_.patch_size_px / 2;
  const double scale_factor = static_cast<float>(config_.scale_factor);  // cv::ORB stores it as float

  // Features per level: a geometric share of max_detections (cv::ORB's split).
  std::vector<int> per_level(static_cast<size_t>(nlevels));
  const float factor = static_cast<float>(1.0 / scale_factor);
  float desired = max_detections_ * (1 - factor) / (1 - static_cast<float>(std::pow(static_cast<double>(factor), static_cast<double>(nlevels))));
  int sum = 0;
  for (int l = 0; l < nlevels - 1; ++l) {
    per_level[static_cast<size_t>(l)] = cvRound(desired);
    sum += per_level[static_cast<size_t>(l)];
    desired *= factor;
  }
  per_level[static_cast<size_t>(nlevels) - 1] = std::max(max_detections_ - sum, 0);

  // Pyramids: each level resized from the one above (level 1 from the image), masks too and
  // then cut to pixels whose whole footprint was usable.
  levels_.resize(static_cast<size_t>(nlevels));
  masks_.resize(static_cast<size_t>(nlevels));
  levels_[0] = image;
  masks_[0] = mask;
  std::vector<float> scales(static_cast<size_t>(nlevels));
  for (int l = 0; l < nlevels; ++l) {
    scales[static_cast<size_t>(l)] = static_cast<float>(std::pow(scale_factor, static_cast<double>(l)));
    if (l == 0) continue;
    const float inv = 1.0f / scales[static_cast<size_t>(l)];
    const cv::Size sz(cvRound(image.cols * inv), cvRound(image.rows * inv));
    cv::resize(levels_[static_cast<size_t>(l) - 1], levels_[static_cast<size_t>(l)], sz, 0, 0, cv::INTER_LINEAR_EXACT);
    if (mask.empty()) {
      masks_[static_cast<size_t>(l)].release();  // no stale mask from an earlier call
    } else {
      cv::resize(masks_[static_cast<size_t>(l) - 1], masks_[static_cast<size_t>(l)], sz, 0, 0, cv::INTER_LINEAR_EXACT);
      cv::threshold(masks_[static_cast<size_t>(l)], masks_[static_cast<size_t>(l)], 254, 0, cv::THRESH_TOZERO);
    }
  }

  for (int l = 0; l < nlevels; ++l) {
    const cv::Mat& img = levels_[static_cast<size_t>(l)];
    const cv::Mat& m = masks_[static_cast<size_t>(l)];
    // FAST where keypoints can survive the mask, plus its support (see the header).
    cv::Rect roi(0, 0, img.cols, img.rows);
    if (!m.empty()) {
      const cv::Rect box = cv::boundingRect(m);
      if (box.area() == 0) continue;
      roi = cv::Rect(box.x - kFastSupport, box.y - kFastSupport, box.width + 2 * kFastSupport, box.height + 2 * kFastSupport) &
            cv::Rect(0, 0, img.cols, img.rows);
    }
    fast_in_bands(img, roi, config_.fast_threshold, level_keypoints_);
    cv::KeyPointsFilter::runByPixelsMask(level_keypoints_, m);
    cv::KeyPointsFilter::runByImageBorder(level_keypoints_, img.size(), edge);
    const int wanted = per_level[static_cast<size_t>(l)];
    cv::KeyPointsFilter::retainBest(level_keypoints_, 2 * wanted);
    const float size = static_cast<float>(config_.patch_size_px) * scales[static_cast<size_t>(l)];
    for_each_keypoint(level_keypoints_, [&](cv::KeyPoint& k) {
      k.octave = l;
      k.size = size;
      k.response = harris_response(img, k.pt);
    });
    cv::KeyPointsFilter::retainBest(level_keypoints_, wanted);
    const float scale = scales[static_cast<size_t>(l)];
    if (orient)
      for_each_keypoint(level_keypoints_, [&](cv::KeyPoint& k) {
        k.angle = ic_angle(img, k.pt, half_patch, umax_);
        k.pt *= scale;
      });
    else
      for (cv::KeyPoint& k : level_keypoints_) k.pt *= scale;
    keypoints.insert(keypoints.end(), level_keypoints_.begin(), level_keypoints_.end());
  }
}

void OrbDetector::describe(const std::vector<cv::Mat>& pyramid, std::vector<cv::KeyPoint>& keypoints, cv::Mat& descriptors) {
  CV_Assert(can_describe() && !pyramid.empty() && scales_.size() == pyramid.size());
  // cv::ORB::compute with provided keypoints: the border filter, then the keypoints grouped by
  // level (stable).
  cv::KeyPointsFilter::runByImageBorder(keypoints, pyramid[0].size(), config_.patch_size_px);
  if (keypoints.empty()) {
    descriptors.release();
    return;
  }
  int top = 0;
  bool sorted = true;
  for (size_t i = 0; i < keypoints.size(); ++i) {
    CV_Assert(keypoints[i].octave >= 0 && keypoints[i].octave < static_cast<int>(pyramid.size()));
    if (i > 0 && keypoints[i].octave < keypoints[i - 1].octave) sorted = false;
    top = std::max(top, keypoints[i].octave);
  }
  if (!sorted) {
    by_level_.clear();
    for (int l = 0; l <= top; ++l)
      for (const cv::KeyPoint& k : keypoints)
        if (k.octave == l) by_level_.push_back(k);
    keypoints.swap(by_level_);
  }
  // The tests compare pixels of each level smoothed by a 7 x 7 Gaussian (sigma 2). cv::ORB smooths
  // each level inside a larger buffer, its border mirrored (BORDER_REFLECT_101): GaussianBlur of
  // such a submatrix takes OpenCV's general separable filter, not its bit-exact fixed-point one,
  // so the level is smoothed the same way here, as a submatrix of a mirrored copy.
  constexpr int kBlurBorder = 4;  // >= the kernel's radius 3
  blurred_.resize(pyramid.size());
  for (int l = 0; l <= top; ++l) {
    cv::Mat& ext = blurred_[static_cast<size_t>(l)];
    const cv::Mat& level = pyramid[static_cast<size_t>(l)];
    cv::copyMakeBorder(level, ext, kBlurBorder, kBlurBorder, kBlurBorder, kBlurBorder, cv::BORDER_REFLECT_101 | cv::BORDER_ISOLATED);
    cv::Mat inner = ext(cv::Rect(kBlurBorder, kBlurBorder, level.cols, level.rows));
    cv::GaussianBlur(inner, inner, cv::Size(7, 7), 2, 2, cv::BORDER_REFLECT_101);
  }
  const int half_patch = config_.patch_size_px / 2;
  descriptors.create(static_cast<int>(keypoints.size()), 32, CV_8U);
  for (size_t i = 0; i < keypoints.size(); ++i) {
    cv::KeyPoint& k = keypoints[i];
    const size_t l = static_cast<size_t>(k.octave);
    const float inv_scale = 1.f / scales_[l];
    // Level coordinates as cv::ORB recovers them from the level-0 position.
    const cv::Point2f level_pt(static_cast<float>(cvRound(k.pt.x * inv_scale)), static_cast<float>(cvRound(k.pt.y * inv_scale)));
    k.angle = ic_angle(pyramid[l], level_pt, half_patch, umax_);
    describe_one(blurred_[l], cvRound(k.pt.x * inv_scale) + kBlurBorder, cvRound(k.pt.y * inv_scale) + kBlurBorder, k.angle,
                 pattern_.data(),
                 descriptors.ptr<uchar>(static_cast<int>(i)));
  }
}

}  // namespace lvo::image
