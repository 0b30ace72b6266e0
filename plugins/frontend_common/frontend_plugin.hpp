#pragma once
// The ABI glue every frontend plugin shares: views in, algorithm, plugin-owned array out.
#include <algorithm>
#include <chrono>

#include "frame_input.hpp"
#include "motion_prediction.hpp"
#include "pixel_match.hpp"
#include "lvo/sdk/plugin.hpp"

namespace lvo::image {

/// Runs `algorithm.match(prev, cur, hint)` on checked inputs and publishes the result through
/// `buffer`, with the call's detection time (algorithm.detect_ms()) and the rest as match time.
template <class Algorithm>
void run_frontend(Algorithm& algorithm, CorrespondenceBuffer& buffer, const lvo_frame_view& prev,
                  const lvo_frame_view& cur, const lvo_motion_hint* hint, lvo_correspondences_2d_out& out) {
  const auto t0 = std::chrono::steady_clock::now();
  const FrameImage p = to_frame_image(prev), c = to_frame_image(cur);
  require_same_size(p, c);
  const auto& matches = algorithm.match(p, c, MotionPrediction(prev, hint));
  const double call_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  buffer.publish(matches, c.image.cols, algorithm.num_features_prev(), algorithm.num_features_cur(), out,
                 algorithm.detect_ms(), std::max(0.0, call_ms - algorithm.detect_ms()));
}

}  // namespace lvo::image
