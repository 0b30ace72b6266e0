#include "klt_tracker.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "corner_selection.hpp"
#include "grid_bucketing.hpp"

namespace lvo::image {

namespace {

// A filled disc on a W-periodic occupancy image: drawn at x and at x -+ W so it wraps.
void draw_wrapped_disc(cv::Mat& occupancy, cv::Point2f p, double radius) {
  const int r = std::max(0, static_cast<int>(std::lround(radius)));
  const int y = static_cast<int>(std::lround(p.y));
  for (int shift : {-occupancy.cols, 0, occupancy.cols})
    cv::circle(occupancy, {static_cast<int>(std::lround(p.x)) + shift, y}, r, cv::Scalar(255), cv::FILLED);
}


// GFTT keeps corners min_distance apart in the padded image, where columns 0 and W-1 are far
// apart; corners on both sides of the seam can therefore be too close. Keep the stronger.
void drop_seam_neighbours(std::vector<cv::Point2f>& corners, std::vector<float>& quality, int width,
                          double min_distance) {
  std::vector<size_t> near_seam;
  for (size_t i = 0; i < corners.size(); ++i)
    if (corners[i].x < min_distance || corners[i].x > width - 1 - min_distance) near_seam.push_back(i);
  std::vector<bool> dropped(corners.size(), false);
  for (size_t a = 0; a < near_seam.size(); ++a)
    for (size_t b = a + 1; b < near_seam.size(); ++b) {
      const size_t i = near_seam[a], j = near_seam[b];
      if (dropped[i] || dropped[j]) continue;
      const double dx = circular_dx(corners[i].x, corners[j].x, width), dy = corners[j].y - corners[i].y;
      if (dx * dx + dy * dy < min_distance * min_distance) dropped[quality[i] >= quality[j] ? j : i] = true;
    }
  size_t kept = 0;
  for (size_t i = 0; i < corners.size(); ++i)
    if (!dropped[i]) {
      corners[kept] = corners[i];
      quality[kept++] = quality[i];
    }
  corners.resize(kept);
  quality.resize(kept);
}

}  // namespace

KltTracker::KltTracker(const KltConfig& config) : config_(config) {
  if (config_.max_tracks < 1 || config_.min_tracks < 0 || config_.min_tracks > config_.max_tracks)
    throw std::invalid_argument("KLT: need 0 <= min_tracks <= max_tracks and max_tracks >= 1");
  if (config_.win_size_px < 3 || config_.pyramid_levels < 0 || config_.max_iterations < 1)
    throw std::invalid_argument("KLT: win_size_px >= 3, pyramid_levels >= 0, max_iterations >= 1");
  if (!(config_.fb_max_error_px > 0) || !(config_.min_distance_px > 0) || !(config_.quality_level > 0) ||
      config_.bucket_cell_px < 1 || config_.mask_erosion_px < 0)
    throw std::invalid_argument("KLT: fb_max_error_px, min_distance_px, quality_level > 0; bucket_cell_px >= 1");
}

void KltTracker::reset() {
  tracks_.clear();
  tracks_frame_id_.reset();
  reference_tracks_.clear();
  reference_frame_id_.reset();
  pyramids_.clear();
  matches_.clear();
  next_id_ = 0;
  num_prev_ = detections_run_ = full_pyramid_retries_ = 0;
  match_state_.top_ups = 0;
}

// LK can follow a point about half a window per level, doubling per level: the seam band must
// hold that motion plus the window itself.
int KltTracker::band_px() const { return (config_.win_size_px / 2 + 1) * (1 << config_.pyramid_levels) + config_.win_size_px; }

KltTracker::Pyramid KltTracker::build_pyramid(const FrameImage& frame, int max_level) const {
  Pyramid p;
  p.id = frame.id;
  p.width = frame.image.cols;
  p.height = frame.image.rows;
  p.padded = pad_for_wrap(frame.image, frame.mask, band_px(), 0);
  p.padded.pick_mask.release();  // the pyramid may outlive the call; only the image is tracked on
  const cv::Size win(config_.win_size_px, config_.win_size_px);
  // Level l does not depend on how many levels are built, so a deeper pyramid tracks the same.
  p.max_level = cv::buildOpticalFlowPyramid(p.padded.image, p.levels, win, max_level);
  return p;
}

KltTracker::PyramidPtr KltTracker::pyramid_of(const FrameImage& frame, int max_level) {
  const auto t0 = std::chrono::steady_clock::now();
  bool built = false;
  PyramidPtr p = pyramids_.get_if(
      frame, [&](const Pyramid& c) { return c.max_level >= max_level; },
      [&](const FrameImage& f) { return build_pyramid(f, max_level); }, &built);
  if (built) detect_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return p;
}

// The whole pyramid: it serves the predicted levels and the full-pyramid retry alike. On a
// pipelined host (prepare() on another thread than match()), while most calls top up, also
// the corner response a top-up in this frame would need: the projecting thread has time to
// spare, the matching thread none. Otherwise it would mostly add work for frames never topped up.
void KltTracker::prepare(const FrameImage& frame) {
  if (frame.image.empty()) return;
  const std::thread::id matcher = match_state_.thread.load();
  const bool response = matcher != std::thread::id() && matcher != std::this_thread::get_id() &&
                        std::popcount(match_state_.top_ups.load()) >= 4;
  pyramids_.prepare(
      frame, [&](const Pyramid& c) { return c.max_level >= config_.pyramid_levels && (!response || !c.response.eig.empty()); },
      [&](const FrameImage& f) {
        Pyramid p = build_pyramid(f, config_.pyramid_levels);
        if (response) p.response = corner_response(p.padded.image, true);
        return p;
      });
}

const std::vector<PixelMatch>& KltTracker::match(const FrameImage& prev, const FrameImage& cur,
                                                 const MotionPrediction& prediction) {
  require_same_size(prev, cur);
  match_state_.thread = std::this_thread::get_id();
  matches_.clear();
  detect_ms_ = 0;
  if (cur.image.empty()) {
    reset();
    return matches_;
  }
  const int levels = prediction.available() ? std::min(config_.predicted_pyramid_levels, config_.pyramid_levels)
                                            : config_.pyramid_levels;
  PyramidPtr prev_pyr = pyramid_of(prev, levels);
  // Which tracks prev has: the last cur's continue; a reference that is prev again (a
  // keyframe) gives its own once more; any other frame starts afresh.
  if (tracks_frame_id_ && *tracks_frame_id_ == prev.id && tracks_size_ == prev.image.size()) {
    reference_tracks_ = tracks_;
  } else if (!(reference_frame_id_ && *reference_frame_id_ == prev.id && reference_size_ == prev.image.size())) {
    start_tracks(prev, *prev_pyr);
    reference_tracks_ = tracks_;
  }
  reference_frame_id_ = prev.id;
  reference_size_ = prev.image.size();
  tracks_ = reference_tracks_;
  num_prev_ = tracks_.size();

  PyramidPtr cur_pyr = prev.id == cur.id ? prev_pyr : pyramid_of(cur, levels);
  const std::vector<Track> before = levels < config_.pyramid_levels ? tracks_ : std::vector<Track>{};
  track_into(cur, *prev_pyr, *cur_pyr, prediction, levels);
  // A prediction far off (a sudden change of motion) loses most tracks on the few predicted
  // levels: track again with the whole pyramid, from the prediction, before giving them up.
  if (levels < config_.pyramid_levels && 2 * tracks_.size() < before.size()) {
    tracks_ = before;
    matches_.clear();
    prev_pyr = pyramid_of(prev, config_.pyramid_levels);
    cur_pyr = prev.id == cur.id ? prev_pyr : pyramid_of(cur, config_.pyramid_levels);
    track_into(cur, *prev_pyr, *cur_pyr, prediction, config_.pyramid_levels);
    ++full_pyramid_retries_;
  }
  drop_crowded_tracks(cur.image.cols, cur.image.rows);
  const bool topped_up = static_cast<int>(tracks_.size()) < config_.min_tracks || tracks_.empty();
  if (topped_up) {
    const auto t0 = std::chrono::steady_clock::now();
    top_up(cur, *cur_pyr);
    detect_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  match_state_.top_ups = ((match_state_.top_ups.load() << 1) | (topped_up ? 1u : 0u)) & 0xffu;

  tracks_frame_id_ = cur.id;
  tracks_size_ = cur.image.size();
  pyramids_.keep(prev_pyr, cur_pyr);  // prev stays while it is the keyframe; cur is the next prev
  return matches_;
}

void KltTracker::start_tracks(const FrameImage& frame, const Pyramid& pyr) {
  tracks_.clear();
  top_up(frame, pyr);
}

void KltTracker::track_into(const FrameImage& cur, const Pyramid& prev_pyr, const Pyramid& cur_pyr,
                            const MotionPrediction& prediction, int max_level) {
  if (tracks_.empty()) return;
  p0_.clear();
  p1_.clear();
  for (const Track& t : tracks_) {
    p0_.push_back(prev_pyr.padded.to_padded(t.pt));
    // Padded coordinates are not wrapped: a prediction across the seam lands in the band.
    p1_.push_back(prev_pyr.padded.to_padded(prediction.predict_or_shift(t.pt)));
  }
  const int flags = prediction.available() ? cv::OPTFLOW_USE_INITIAL_FLOW : 0;
  const cv::Size win(config_.win_size_px, config_.win_size_px);
  const cv::TermCriteria stop(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, config_.max_iterations, 0.01);
  predicted_ = p1_;  // LK overwrites p1_
  cv::calcOpticalFlowPyrLK(prev_pyr.levels, cur_pyr.levels, p0_, p1_, ok_fwd_, err_, win, max_level, stop, flags);
  // Backward from where the forward pass ended, started at the mirror of the prediction (the
  // same prior, applied the other way), so the check does not start at the answer p0.
  back_.resize(p1_.size());
  for (size_t i = 0; i < p1_.size(); ++i) back_[i] = p1_[i] - (predicted_[i] - p0_[i]);
  cv::calcOpticalFlowPyrLK(cur_pyr.levels, prev_pyr.levels, p1_, back_, ok_bwd_, err_, win, max_level, stop, flags);

  std::vector<Track> alive;
  alive.reserve(tracks_.size());
  for (size_t i = 0; i < tracks_.size(); ++i) {
    if (!ok_fwd_[i] || !ok_bwd_[i]) continue;
    const double fb = cv::norm(back_[i] - p0_[i]);
    if (!(fb <= config_.fb_max_error_px)) continue;
    const cv::Point2f pt = cur_pyr.padded.to_original(p1_[i]);
    if (!usable_at(cur.mask, pt)) continue;  // left the image vertically, or onto invalid pixels
    alive.push_back({pt, tracks_[i].id, tracks_[i].age + 1});
    matches_.push_back({tracks_[i].pt, pt, static_cast<float>(1.0 - fb / config_.fb_max_error_px)});
  }
  tracks_ = std::move(alive);
}

// Tracks that converged onto the same structure carry the same information twice; keep the
// older one (longer history = better verified).
void KltTracker::drop_crowded_tracks(int width, int height) {
  std::stable_sort(tracks_.begin(), tracks_.end(), [](const Track& a, const Track& b) { return a.age > b.age; });
  cv::Mat occupied = cv::Mat::zeros(height, width, CV_8UC1);
  std::vector<Track> kept;
  for (const Track& t : tracks_) {
    if (usable_at(occupied, t.pt)) continue;
    draw_wrapped_disc(occupied, t.pt, config_.min_distance_px / 2.0);
    kept.push_back(t);
  }
  tracks_ = std::move(kept);
}

void KltTracker::top_up(const FrameImage& frame, const Pyramid& pyr) {
  const int wanted = config_.max_tracks - static_cast<int>(tracks_.size());
  const PaddedFrame& padded = pyr.padded;
  if (wanted <= 0 || padded.image.empty()) return;
  ++detections_run_;
  // Where new corners may go: usable, away from invalid pixels, away from existing tracks.
  cv::Mat allowed = erode_mask_wrapped(frame.mask, config_.mask_erosion_px);
  cv::Mat blocked = cv::Mat::zeros(allowed.size(), CV_8UC1);
  for (const Track& t : tracks_) draw_wrapped_disc(blocked, t.pt, config_.min_distance_px);
  allowed.setTo(0, blocked);
  if (cv::countNonZero(allowed) == 0) return;
  // Picked on the pyramid's padded image (the same padding), inside the original area only.
  cv::Mat pick_mask = cv::Mat::zeros(padded.image.size(), CV_8UC1);
  pick_mask(cv::Rect(padded.band_x, padded.band_y, frame.image.cols, frame.image.rows)).setTo(255, allowed);
  std::vector<cv::Point2f> corners;
  std::vector<float> quality;
  const CornerResponse response = pyr.response.eig.empty() ? corner_response(padded.image, false) : pyr.response;
  select_corners(response, pick_mask, 4 * wanted, config_.quality_level, config_.min_distance_px, corners, quality);
  for (cv::Point2f& c : corners) c = padded.to_original(c);
  drop_seam_neighbours(corners, quality, frame.image.cols, config_.min_distance_px);
  for (int i : bucket_select(corners, quality, frame.image.size(), config_.bucket_cell_px, wanted))
    tracks_.push_back({corners[static_cast<size_t>(i)], next_id_++, 0});
}

}  // namespace lvo::image
