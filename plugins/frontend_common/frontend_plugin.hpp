#pragma once
// The ABI glue every frontend plugin shares: views in, algorithm, plugin-owned array out.
#include "frame_input.hpp"
#include "pixel_match.hpp"
#include "lvo/sdk/plugin.hpp"

namespace lvo::image {

/// Runs `algorithm.match(prev, cur)` on checked inputs and publishes the result through `buffer`.
template <class Algorithm>
void run_frontend(Algorithm& algorithm, CorrespondenceBuffer& buffer, const lvo_frame_view& prev,
                  const lvo_frame_view& cur, lvo_correspondences_2d_out& out) {
  const FrameImage p = to_frame_image(prev), c = to_frame_image(cur);
  require_same_size(p, c);
  const auto& matches = algorithm.match(p, c);
  buffer.publish(matches, c.image.cols, algorithm.num_features_prev(), algorithm.num_features_cur(), out);
}

}  // namespace lvo::image
