#include "feature_detectors.hpp"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "brisk_detection.hpp"

namespace lvo::image {

namespace {

// cv::BRISK with BriskDetector's detection (same keypoints, a fraction of the time) and
// cv::BRISK's own description (which computes the orientations).
class FastBrisk final : public cv::Feature2D {
 public:
  explicit FastBrisk(const BriskConfig& c)
      : detector_(c), brisk_(cv::BRISK::create(c.threshold, c.n_octaves, static_cast<float>(c.pattern_scale))) {}

  void detectAndCompute(cv::InputArray image, cv::InputArray mask, std::vector<cv::KeyPoint>& keypoints,
                        cv::OutputArray descriptors, bool use_provided_keypoints) override {
    if (!use_provided_keypoints) {
      cv::Mat grey = image.getMat();
      if (grey.type() != CV_8UC1) cv::cvtColor(grey, grey, cv::COLOR_BGR2GRAY);
      detector_.detect(grey, mask.getMat(), keypoints);
      if (!descriptors.needed()) return;
    }
    brisk_->detectAndCompute(image, cv::noArray(), keypoints, descriptors, true);
  }
  int descriptorSize() const override { return brisk_->descriptorSize(); }
  int descriptorType() const override { return brisk_->descriptorType(); }
  int defaultNorm() const override { return brisk_->defaultNorm(); }
  cv::String getDefaultName() const override { return "lvo.FastBrisk"; }

 private:
  BriskDetector detector_;
  cv::Ptr<cv::BRISK> brisk_;
};

}  // namespace

cv::Ptr<cv::Feature2D> make_orb(const OrbConfig& c, int max_detections) {
  if (c.patch_size_px < 3 || c.n_levels < 1 || c.scale_factor <= 1.0 || c.fast_threshold < 1)
    throw std::invalid_argument("ORB: patch_size_px >= 3, n_levels >= 1, scale_factor > 1, fast_threshold >= 1");
  // edgeThreshold = patchSize as OpenCV recommends: keypoints keep a full patch at every level.
  return cv::ORB::create(std::max(1, max_detections), static_cast<float>(c.scale_factor), c.n_levels, c.patch_size_px,
                         0, 2, cv::ORB::HARRIS_SCORE, c.patch_size_px, c.fast_threshold);
}

int orb_band_px(const OrbConfig& c) {
  // OpenCV drops keypoints within edgeThreshold of each level's border and samples the
  // (rotated) patch up to sqrt(2) * patch/2 away; at level L that is scale^L level-0 pixels.
  const double support = std::max(static_cast<double>(c.patch_size_px), std::ceil(c.patch_size_px / 2.0 * std::sqrt(2.0)));
  return static_cast<int>(std::ceil(support * std::pow(c.scale_factor, c.n_levels - 1))) + 2;
}

cv::Ptr<cv::Feature2D> make_brisk(const BriskConfig& c) {
  if (c.threshold < 1 || c.n_octaves < 0 || c.pattern_scale <= 0)
    throw std::invalid_argument("BRISK: threshold >= 1, n_octaves >= 0, pattern_scale > 0");
  return cv::makePtr<FastBrisk>(c);
}

int brisk_band_px(const BriskConfig& c) {
  // OpenCV's BRISK drops keypoints (already in detect(), which computes orientations) whose
  // sampling pattern would leave the image: a border of about 2 * 0.9 * size * pattern_scale,
  // with keypoint sizes up to 12 * 1.5 * 2^(octaves - 1) (12 for a single scale).
  const double largest_size = c.n_octaves == 0 ? 12.0 : 18.0 * std::pow(2.0, c.n_octaves - 1);
  return static_cast<int>(std::ceil(1.8 * largest_size * c.pattern_scale)) + 2;
}

}  // namespace lvo::image
