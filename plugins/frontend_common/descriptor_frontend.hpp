#pragma once
// The orb / brisk frontend: detect on valid pixels of a wrap-padded image, bucket, describe,
// match. Per-frame features live in a FrameCache under frame_id: prepare() detects ahead of
// match() (maybe on another thread), match() describes a frame the first time it sees it, and
// the reference frame stays cached while it is prev, so with keyframes (K,f1), (K,f2), ... and
// without them (f1,f2), (f2,f3), ... every frame is detected and described once.
#include <cstdint>
#include <functional>
#include <vector>

#include <opencv2/features2d.hpp>

#include "descriptor_matching.hpp"
#include "frame_cache.hpp"
#include "frame_input.hpp"
#include "motion_prediction.hpp"
#include "wrap_padding.hpp"

namespace lvo::image {

struct DescriptorFrontendConfig {
  int max_features = 1000;   ///< features kept per frame after bucketing
  int detect_oversample = 4;  ///< the detector proposes this many times max_features before bucketing
  int bucket_cell_px = 32;   ///< square bucketing cell
  int mask_erosion_px = 1;   ///< keypoints keep this distance from invalid pixels (their black holes make fake corners)
  bool subpixel = true;      ///< refine each match's cur position with one Lucas-Kanade solve
  MatchingConfig matching;
};

class DescriptorFrontend {
 public:
  /// Keypoint detection on (padded image, pick mask), replacing detector->detect (same result, faster).
  using DetectFn = std::function<void(const cv::Mat& image, const cv::Mat& mask, std::vector<cv::KeyPoint>& keypoints)>;
  /// A description that reuses what detection built: `take` is called right after the DetectFn
  /// and returns its pyramid (kept with the frame); `describe` later computes the descriptors of
  /// the keypoints kept from that detection (padded coordinates) on it, replacing
  /// detector->compute with the same result (it may drop and reorder keypoints as compute does).
  struct PyramidDescriber {
    std::function<std::vector<cv::Mat>()> take;
    std::function<void(const std::vector<cv::Mat>& pyramid, std::vector<cv::KeyPoint>& keypoints, cv::Mat& descriptors)>
        describe;
  };

  /// `band_px`: wrap/mirror band the detector needs (see feature_detectors.hpp). `detect`, if
  /// given, finds the keypoints; `detector` still describes them, unless `describer` is given.
  /// Either way describing happens in match(), detection in prepare() (on a pipelined host the
  /// two threads then take about as long).
  DescriptorFrontend(cv::Ptr<cv::Feature2D> detector, int band_px, const DescriptorFrontendConfig& config,
                     DetectFn detect = {}, PyramidDescriber describer = {});

  /// Correspondences prev -> cur, valid until the next call. With a prediction (and
  /// matching.search_radius_px > 0) each prev feature is compared with the cur features near
  /// its predicted position only. prev may be any frame (a keyframe, the last cur, another).
  const std::vector<PixelMatch>& match(const FrameImage& prev, const FrameImage& cur,
                                       const MotionPrediction& prediction = {});
  /// Detects `frame`'s keypoints for a later match(); may run concurrently with match().
  void prepare(const FrameImage& frame);
  void reset();

  /// Features of one frame (detected and described, original-image coordinates).
  FeatureSet detect_and_describe(const FrameImage& frame);

  size_t num_features_prev() const { return num_prev_; }
  size_t num_features_cur() const { return num_cur_; }
  /// How many frames went through the detector since construction/reset (cache diagnostics;
  /// read it while no prepare() runs).
  size_t frames_detected() const { return frames_detected_; }
  /// How many frames match() described since construction/reset (each once, however often it is prev).
  size_t frames_described() const { return frames_described_; }
  /// Frames the cache holds (reference, last cur, prepared ahead).
  size_t frames_cached() const { return cache_.size(); }
  /// Milliseconds the last match() spent detecting and describing (0 when both frames were
  /// described before; describing a prepared cur is the usual part).
  double detect_ms() const { return detect_ms_; }

 private:
  struct FeatureFrame {
    uint64_t id = 0;
    int width = 0, height = 0;
    bool described = false;           // descriptors (and the pyramid) computed
    std::vector<cv::Mat> detector_pyramid;  // from the PyramidDescriber until described
    FeatureSet features;              // keypoints from detection; descriptors once described
    PaddedFrame padded;               // image kept for describing and the sub-pixel refinement
    std::vector<cv::Mat> lk_pyramid;  // of padded.image, for the refinement (empty without it)
  };
  using Detected = FrameCache<FeatureFrame>::Ptr;
  using Described = Detected;  // described == true
  Described described(const FrameImage& frame);  // cached, or computed and timed
  FeatureFrame detect(const FrameImage& frame);  // runs under the cache's compute lock
  FeatureFrame describe(const FeatureFrame& detected) const;

  cv::Ptr<cv::Feature2D> detector_;
  DetectFn detect_;
  PyramidDescriber describer_;
  int band_px_;
  DescriptorFrontendConfig config_;
  FrameCache<FeatureFrame> cache_;
  std::vector<PixelMatch> matches_;
  size_t num_prev_ = 0, num_cur_ = 0, frames_described_ = 0;
  size_t frames_detected_ = 0;  // written by detect() only (serialized)
  double detect_ms_ = 0;
};

}  // namespace lvo::image
