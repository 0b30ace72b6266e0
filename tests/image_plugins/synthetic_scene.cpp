#include "synthetic_scene.hpp"

#include <algorithm>
#include <cmath>

#include "wrap_padding.hpp"

namespace lvo::test {

namespace {

// 1 inside |a| < half, 0 outside, with an erf edge of width ~sigma: a blurred box profile.
double soft_box(double a, double half, double sigma) {
  return 0.5 * (std::erf((a + half) / sigma) - std::erf((a - half) / sigma));
}

constexpr double kEdgeSigmaPx = 0.8;  // edge softness: keeps the scene band-limited enough for LK
constexpr double kBackground = 90.0;

}  // namespace

SyntheticScene::SyntheticScene(const SceneOptions& options) : options_(options) {
  cv::RNG rng(options.seed);
  const int n = static_cast<int>(options.shapes_per_kpx * options.width * options.height / 1000.0);
  for (int i = 0; i < n; ++i) {
    Shape s;
    s.cx = rng.uniform(0.0, static_cast<double>(options.width));
    s.cy = rng.uniform(-4.0, options.height + 4.0);
    s.half_w = rng.uniform(1.5, 9.0);
    s.half_h = rng.uniform(1.5, 9.0);
    s.angle = rng.uniform(0.0, CV_PI);
    s.amplitude = (rng.uniform(0, 2) ? 1.0 : -1.0) * rng.uniform(25.0, 80.0);
    shapes_.push_back(s);
  }
}

cv::Mat SyntheticScene::render(double du, double dv, double noise_sigma, uint64_t noise_seed) const {
  const int w = options_.width, h = options_.height;
  cv::Mat acc(h, w, CV_32FC1, cv::Scalar(kBackground));
  for (const Shape& s : shapes_) {
    const double cx = s.cx + du, cy = s.cy + dv;
    const double reach = std::hypot(s.half_w, s.half_h) + 3.0 * kEdgeSigmaPx;
    const double ca = std::cos(s.angle), sa = std::sin(s.angle);
    const int y0 = std::max(0, static_cast<int>(std::floor(cy - reach)));
    const int y1 = std::min(h - 1, static_cast<int>(std::ceil(cy + reach)));
    const int x0 = static_cast<int>(std::floor(cx - reach)), x1 = static_cast<int>(std::ceil(cx + reach));
    for (int y = y0; y <= y1; ++y) {
      for (int xx = x0; xx <= x1; ++xx) {
        const int x = ((xx % w) + w) % w;  // the cylinder: columns wrap
        const double dx = image::circular_dx(static_cast<float>(cx), static_cast<float>(x), w);
        const double dy = y - cy;
        const double a = ca * dx + sa * dy, b = -sa * dx + ca * dy;
        acc.at<float>(y, x) += static_cast<float>(s.amplitude * soft_box(a, s.half_w, kEdgeSigmaPx) *
                                                  soft_box(b, s.half_h, kEdgeSigmaPx));
      }
    }
  }
  if (noise_sigma > 0) {
    cv::Mat noise(h, w, CV_32FC1);
    cv::RNG rng(noise_seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, noise_sigma);
    acc += noise;
  }
  cv::Mat out;
  acc.convertTo(out, CV_8U);
  return out;
}

image::FrameImage make_frame(uint64_t id, const cv::Mat& image, const cv::Mat& mask) {
  image::FrameImage f;
  f.id = id;
  f.image = image;
  f.mask = mask.empty() ? cv::Mat(image.size(), CV_8UC1, cv::Scalar(255)) : mask;
  return f;
}

void add_dropouts(image::FrameImage& frame, double dropout, uint64_t seed) {
  cv::Mat u(frame.image.size(), CV_32FC1);
  cv::RNG rng(seed);
  rng.fill(u, cv::RNG::UNIFORM, 0.0, 1.0);
  const cv::Mat dropped = u < dropout;
  frame.image = frame.image.clone();
  frame.mask = frame.mask.clone();
  frame.image.setTo(0, dropped);
  frame.mask.setTo(0, dropped);
}

DisplacementStats displacement_stats(const std::vector<image::PixelMatch>& matches, double du, double dv,
                                     double tol_px, int width) {
  DisplacementStats s;
  for (const image::PixelMatch& m : matches) {
    ++s.total;
    const double ex = image::circular_dx(m.prev.x, m.cur.x, width) - du;
    const double ey = (m.cur.y - m.prev.y) - dv;
    if (std::hypot(std::remainder(ex, width), ey) > tol_px) continue;
    ++s.within;
    // Wrapped: the raw column difference disagrees with the short-way-round one.
    if (std::abs((m.cur.x - m.prev.x) - image::circular_dx(m.prev.x, m.cur.x, width)) > width / 2.0) ++s.across_seam;
  }
  return s;
}

lvo_scan_view ScanBuffers::view() const {
  lvo_scan_view v{};
  v.struct_size = sizeof(lvo_scan_view);
  v.height = height;
  v.width = width;
  v.range_m = range_m.empty() ? nullptr : range_m.data();
  v.signal = signal.empty() ? nullptr : signal.data();
  v.near_ir = near_ir.empty() ? nullptr : near_ir.data();
  v.reflectivity = reflectivity.empty() ? nullptr : reflectivity.data();
  v.valid = valid.empty() ? nullptr : valid.data();
  v.udp_profile = udp_profile;
  return v;
}

ScanBuffers make_scan(const cv::Mat& image_u8, double scale) {
  ScanBuffers s;
  s.height = image_u8.rows;
  s.width = image_u8.cols;
  const size_t n = image_u8.total();
  s.range_m.assign(n, 10.0f);
  s.valid.assign(n, 1);
  for (size_t i = 0; i < n; ++i) {
    const auto value = static_cast<uint16_t>(std::lround(image_u8.data[i] * scale));
    s.signal.push_back(value);
    s.near_ir.push_back(value);
    s.reflectivity.push_back(value);
  }
  return s;
}

}  // namespace lvo::test
