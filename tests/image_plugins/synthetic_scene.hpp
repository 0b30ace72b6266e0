#pragma once
// Synthetic test images with exactly known motion. The scene is analytic (soft-edged rotated
// rectangles on a 360-degree cylinder), so it can be rendered at any sub-pixel shift and at any
// circular (across-the-seam) shift without interpolation error.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "frame_input.hpp"
#include "pixel_match.hpp"
#include "lvo/sdk/abi.h"

namespace lvo::test {

struct SceneOptions {
  int width = 1024;
  int height = 128;
  double shapes_per_kpx = 5.0;  ///< shapes per 1000 pixels of image area
  uint32_t seed = 1;
};

class SyntheticScene {
 public:
  explicit SyntheticScene(const SceneOptions& options);

  /// The scene moved by (du, dv) pixels (content at x appears at x + du, circularly in x),
  /// plus Gaussian noise of `noise_sigma` grey levels (seeded by `noise_seed`), as CV_8U.
  cv::Mat render(double du, double dv, double noise_sigma = 1.0, uint64_t noise_seed = 7) const;
  const SceneOptions& options() const { return options_; }

 private:
  struct Shape {
    double cx, cy, half_w, half_h, angle, amplitude;
  };
  SceneOptions options_;
  std::vector<Shape> shapes_;
};

/// A frame for the frontend algorithms (mask all valid unless given).
image::FrameImage make_frame(uint64_t id, const cv::Mat& image, const cv::Mat& mask = cv::Mat());

/// Random invalid pixels (fraction `dropout`) and their image pixels set to 0, as a projector
/// shows missing returns.
void add_dropouts(image::FrameImage& frame, double dropout, uint64_t seed);

/// Fraction of matches whose displacement equals (du, dv) within tol_px (du taken modulo W).
struct DisplacementStats {
  size_t total = 0;
  size_t within = 0;           ///< displacement within tolerance
  size_t across_seam = 0;      ///< within tolerance AND the point wrapped around the seam
  double fraction() const { return total ? static_cast<double>(within) / static_cast<double>(total) : 0.0; }
};
DisplacementStats displacement_stats(const std::vector<image::PixelMatch>& matches, double du, double dv,
                                     double tol_px, int width);

/// An lvo_scan_view over caller-owned channel arrays (any may be null).
struct ScanBuffers {
  int height = 0, width = 0;
  std::vector<float> range_m;
  std::vector<uint16_t> signal, near_ir, reflectivity;
  std::vector<uint8_t> valid;
  const char* udp_profile = "RNG19_RFL8_SIG16_NIR16";
  lvo_scan_view view() const;
};

/// A scan whose channels are all the scene image (times `scale`) with range 10 m everywhere.
ScanBuffers make_scan(const cv::Mat& image_u8, double scale = 4.0);

}  // namespace lvo::test
