#include "descriptor_frontend.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <opencv2/video/tracking.hpp>

#include "grid_bucketing.hpp"
#include "wrap_padding.hpp"

namespace lvo::image {

namespace {

constexpr int kRefineWindowPx = 11;      // LK window for the refinement, level-0 pixels
constexpr double kMaxRefineStepPx = 2.0;  // more than the coarsest level's quantisation: not the same patch

// The refinement accepts steps of at most kMaxRefineStepPx, well inside one LK window at full
// resolution: a coarser level would only add work (and was measured not to help accuracy).
constexpr int kRefineLevels = 0;

// Detectors report keypoints on their pyramid level's grid: at level l positions are quantised
// to scale^l pixels, so a match's displacement can be off by more than a pixel. One Lucas-Kanade
// solve per match, started at the matched position, moves cur to where prev's patch really is
// (sub-pixel). Matches LK cannot confirm nearby keep their detected positions. The pyramids
// (with derivatives) are built once per frame, with its features.
void refine_matches(const PaddedFrame& prev, const std::vector<cv::Mat>& prev_pyr, const PaddedFrame& cur,
                    const std::vector<cv::Mat>& cur_pyr, const cv::Mat& cur_mask, std::vector<PixelMatch>& matches) {
  if (matches.empty()) return;
  std::vector<cv::Point2f> p0, p1;
  p0.reserve(matches.size());
  p1.reserve(matches.size());
  for (const PixelMatch& m : matches) {
    p0.push_back(prev.to_padded(m.prev));
    p1.push_back(cur.to_padded(m.cur));
  }
  const std::vector<cv::Point2f> detected = p1;
  std::vector<uint8_t> ok;
  std::vector<float> err;
  const cv::TermCriteria stop(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 0.01);
  cv::calcOpticalFlowPyrLK(prev_pyr, cur_pyr, p0, p1, ok, err, cv::Size(kRefineWindowPx, kRefineWindowPx), kRefineLevels,
                           stop, cv::OPTFLOW_USE_INITIAL_FLOW);
  for (size_t i = 0; i < matches.size(); ++i) {
    const cv::Point2f refined = cur.to_original(p1[i]);
    if (ok[i] && cv::norm(p1[i] - detected[i]) <= kMaxRefineStepPx && usable_at(cur_mask, refined))
      matches[i].cur = refined;
  }
}

void build_lk_pyramid(const cv::Mat& image, std::vector<cv::Mat>& pyramid) {
  if (image.empty()) return;
  cv::buildOpticalFlowPyramid(image, pyramid, cv::Size(kRefineWindowPx, kRefineWindowPx), kRefineLevels);
}

}  // namespace

DescriptorFrontend::DescriptorFrontend(cv::Ptr<cv::Feature2D> detector, int band_px,
                                       const DescriptorFrontendConfig& config, DetectFn detect, PyramidDescriber describer)
    : detector_(std::move(detector)), detect_(std::move(detect)), describer_(std::move(describer)), band_px_(band_px),
      config_(config) {
  if (static_cast<bool>(describer_.take) != static_cast<bool>(describer_.describe) || (describer_.take && !detect_))
    throw std::invalid_argument("descriptor frontend: a PyramidDescriber needs both functions and a DetectFn");
  if (!detector_) throw std::invalid_argument("descriptor frontend: no detector");
  if (config_.max_features < 1 || config_.bucket_cell_px < 1 || config_.mask_erosion_px < 0 ||
      config_.detect_oversample < 1)
    throw std::invalid_argument("descriptor frontend: max_features, bucket_cell_px, detect_oversample >= 1, "
                                "mask_erosion_px >= 0");
}

void DescriptorFrontend::reset() {
  cache_.clear();
  matches_.clear();
  num_prev_ = num_cur_ = frames_detected_ = frames_described_ = 0;
}

const std::vector<PixelMatch>& DescriptorFrontend::match(const FrameImage& prev, const FrameImage& cur,
                                                         const MotionPrediction& prediction) {
  require_same_size(prev, cur);
  detect_ms_ = 0;
  const Described p = described(prev);
  const Described c = prev.id == cur.id ? p : described(cur);
  num_prev_ = p->features.keypoints.size();
  num_cur_ = c->features.keypoints.size();
  matches_ = match_features(p->features, c->features, config_.matching, cur.image.cols, prediction);
  if (config_.subpixel) refine_matches(p->padded, p->lk_pyramid, c->padded, c->lk_pyramid, cur.mask, matches_);
  cache_.keep(p, c);  // prev stays while it is the keyframe; cur is the next keyframe or prev
  return matches_;
}

// Detection only: it is about 2/3 of the per-frame work, so the projecting thread detecting
// scan k+1 and the matching thread describing scan k's keypoints and matching take about as
// long each (describing on the projecting thread too would leave the matching thread idle).
void DescriptorFrontend::prepare(const FrameImage& frame) {
  cache_.prepare(frame, [this](const FrameImage& f) { return detect(f); });
}

FeatureSet DescriptorFrontend::detect_and_describe(const FrameImage& frame) {
  const Detected d = cache_.get(frame, [this](const FrameImage& f) { return detect(f); });
  return d->described ? d->features : describe(*d).features;
}

DescriptorFrontend::Described DescriptorFrontend::described(const FrameImage& frame) {
  const auto t0 = std::chrono::steady_clock::now();
  bool computed = false;
  Detected d = cache_.get(frame, [this](const FrameImage& f) { return detect(f); }, &computed);
  if (!d->described) {
    d = std::make_shared<const FeatureFrame>(describe(*d));
    computed = true;
    ++frames_described_;
  }
  if (computed) detect_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return d;
}

DescriptorFrontend::FeatureFrame DescriptorFrontend::detect(const FrameImage& frame) {
  ++frames_detected_;
  FeatureFrame out;
  out.id = frame.id;
  out.width = out.padded.width = frame.image.cols;
  out.height = out.padded.height = frame.image.rows;
  if (frame.image.empty()) return out;
  const cv::Mat pickable = erode_mask_wrapped(frame.mask, config_.mask_erosion_px);
  if (cv::countNonZero(pickable) == 0) return out;
  out.padded = pad_for_wrap(frame.image, pickable, band_px_, band_px_);
  const PaddedFrame& padded = out.padded;

  // 1. Detect on the padded image, centres restricted to usable pixels of the original area.
  std::vector<cv::KeyPoint> detected;
  if (detect_) {
    detect_(padded.image, padded.pick_mask, detected);
    if (describer_.take) out.detector_pyramid = describer_.take();
  } else {
    detector_->detect(padded.image, detected, padded.pick_mask);
  }
  // 2. Spread: round-robin over grid cells (in original coordinates). Detectors that refine
  //    positions (BRISK) may have moved a point off the pixel the mask allowed.
  for (cv::KeyPoint& k : detected) k.pt = padded.to_original(k.pt);
  std::erase_if(detected, [&](const cv::KeyPoint& k) { return !usable_at(pickable, k.pt); });
  for (int i : bucket_select(detected, frame.image.size(), config_.bucket_cell_px, config_.max_features))
    out.features.keypoints.push_back(detected[static_cast<size_t>(i)]);
  out.padded.pick_mask.release();  // detection only; the entry may stay cached for many calls
  return out;
}

// Only match() describes (one thread), and detector_ is not what detect() uses when detect_ is
// given; cv::ORB / cv::BRISK keep no state between calls, so this may overlap a detect().
DescriptorFrontend::FeatureFrame DescriptorFrontend::describe(const FeatureFrame& detected) const {
  FeatureFrame out = detected;  // the image is shared (cv::Mat), never written
  out.described = true;
  if (out.padded.image.empty()) return out;
  // 3. Describe on the padded image, so patches at the seam see the other side of it. The
  //    describer may drop keypoints (too close to the border for its patch).
  std::vector<cv::KeyPoint> kept = detected.features.keypoints;
  for (cv::KeyPoint& k : kept) k.pt = out.padded.to_padded(k.pt);
  if (!out.detector_pyramid.empty())
    describer_.describe(out.detector_pyramid, kept, out.features.descriptors);
  else
    detector_->compute(out.padded.image, kept, out.features.descriptors);
  out.detector_pyramid.clear();  // described: the levels are not needed any more
  for (cv::KeyPoint& k : kept) k.pt = out.padded.to_original(k.pt);
  out.features.keypoints = std::move(kept);
  if (config_.subpixel) build_lk_pyramid(out.padded.image, out.lk_pyramid);
  return out;
}

}  // namespace lvo::image
