#pragma once
// The klt frontend: pyramidal Lucas-Kanade tracking of corners that live across many frames.
// Per call (prev, cur): take the tracks of prev — the last cur's tracks if prev is the last cur
// (they continue), the reference's if prev is still the reference (a keyframe: its tracks are
// followed into each new cur, from the hint-predicted positions), else corners detected afresh
// on prev — track them into cur on wrap-padded images, keep those that pass the
// forward-backward check and land on usable pixels, and top up with new corners in cur when
// fewer than min_tracks remain. New corners are born in cur and match once cur is prev.
// Pyramids live in a FrameCache: prepare() builds them ahead of match(), maybe on another thread.
#include <atomic>
#include <cstdint>
#include <optional>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "corner_selection.hpp"
#include "frame_cache.hpp"
#include "frame_input.hpp"
#include "motion_prediction.hpp"
#include "pixel_match.hpp"
#include "wrap_padding.hpp"

namespace lvo::image {

struct KltConfig {
  int max_tracks = 1000;          ///< top up to this many tracks
  int min_tracks = 500;           ///< re-detect when fewer tracks survive
  int win_size_px = 21;           ///< LK window edge at every pyramid level
  int pyramid_levels = 3;         ///< LK pyramid levels above the full image
  /// Levels when the host predicts the motion: LK then starts at each track's predicted
  /// position, so the pyramid only has to cover the prediction's error, not the whole motion.
  /// If fewer than half the tracks survive, they are tracked again with pyramid_levels.
  int predicted_pyramid_levels = 0;
  int max_iterations = 30;        ///< LK iterations per level
  double fb_max_error_px = 0.5;   ///< forward-backward round trip must return within this distance
  double min_distance_px = 8.0;   ///< new corners keep this distance from each other and from tracks
  double quality_level = 0.01;    ///< GFTT: corner strength relative to the frame's strongest
  int bucket_cell_px = 32;        ///< new corners are spread round-robin over such cells
  int mask_erosion_px = 1;        ///< new corners keep this distance from invalid pixels
};

struct Track {
  cv::Point2f pt;  ///< OpenCV pixel coordinates in the frame the tracks were left in, x in [-0.5, W-0.5)
  uint64_t id = 0;
  int age = 0;     ///< frames this track has been followed through (0 = born in this frame)
};

class KltTracker {
 public:
  explicit KltTracker(const KltConfig& config);

  /// Correspondences prev -> cur (tracks alive in both), valid until the next call. With a
  /// prediction, LK starts at the predicted positions with predicted_pyramid_levels.
  const std::vector<PixelMatch>& match(const FrameImage& prev, const FrameImage& cur,
                                       const MotionPrediction& prediction = {});
  /// Builds `frame`'s pyramid for a later match(); may run concurrently with match().
  void prepare(const FrameImage& frame);
  void reset();

  const std::vector<Track>& tracks() const { return tracks_; }  ///< tracks left in the last cur
  size_t num_features_prev() const { return num_prev_; }
  size_t num_features_cur() const { return tracks_.size(); }
  size_t detections_run() const { return detections_run_; }  ///< corner detections since construction/reset
  /// Calls whose predicted-level tracking lost most tracks and was redone on the whole pyramid.
  size_t full_pyramid_retries() const { return full_pyramid_retries_; }
  /// Milliseconds the last match() spent on per-frame image work: pyramids and new corners.
  double detect_ms() const { return detect_ms_; }

 private:
  struct Pyramid {
    uint64_t id = 0;
    int width = 0, height = 0;
    PaddedFrame padded;
    std::vector<cv::Mat> levels;
    int max_level = -1;  // levels.size() covers 0 .. max_level
    CornerResponse response;  // of padded.image, for a top-up; computed ahead only when pipelined
  };
  // What prepare() needs to know of match(): the thread it runs on (another one than prepare's
  // means a pipelined host) and which of the last 8 calls topped up (bit 0 = the last one).
  struct MatchState {
    std::atomic<std::thread::id> thread{};
    std::atomic<uint32_t> top_ups{0};
    MatchState() = default;
    MatchState(MatchState&& o) noexcept : thread(o.thread.load()), top_ups(o.top_ups.load()) {}
    MatchState& operator=(MatchState&& o) noexcept {
      thread = o.thread.load();
      top_ups = o.top_ups.load();
      return *this;
    }
  };
  using PyramidPtr = FrameCache<Pyramid>::Ptr;

  int band_px() const;
  PyramidPtr pyramid_of(const FrameImage& frame, int max_level);  // cached, or built and timed
  Pyramid build_pyramid(const FrameImage& frame, int max_level) const;
  void start_tracks(const FrameImage& frame, const Pyramid& pyr);
  void track_into(const FrameImage& cur, const Pyramid& prev_pyr, const Pyramid& cur_pyr, const MotionPrediction& prediction,
                  int max_level);
  void drop_crowded_tracks(int width, int height);
  void top_up(const FrameImage& frame, const Pyramid& pyr);

  KltConfig config_;
  std::vector<Track> tracks_;  // in the last cur after a match (in prev during it)
  std::optional<uint64_t> tracks_frame_id_;
  cv::Size tracks_size_;
  std::vector<Track> reference_tracks_;  // in the last prev: followed again while it stays prev
  std::optional<uint64_t> reference_frame_id_;
  cv::Size reference_size_;
  FrameCache<Pyramid> pyramids_;
  MatchState match_state_;
  std::vector<PixelMatch> matches_;
  uint64_t next_id_ = 0;
  size_t num_prev_ = 0, detections_run_ = 0, full_pyramid_retries_ = 0;
  double detect_ms_ = 0;
  std::vector<cv::Point2f> p0_, p1_, predicted_, back_;  // LK buffers, reused
  std::vector<uint8_t> ok_fwd_, ok_bwd_;
  std::vector<float> err_;
};

}  // namespace lvo::image
