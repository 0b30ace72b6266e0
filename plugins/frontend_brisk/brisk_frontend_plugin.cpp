// Frontend "brisk": AGAST corners in a scale space, BRISK binary descriptors, Hamming matching.
// Detection runs on a wrap-padded image so corners at the 360-degree seam are found and matched;
// it is BriskDetector's (cv::BRISK's keypoints at a fraction of the cost, brisk_detection.hpp).
#include <vector>

#include "frontend_params.hpp"
#include "frontend_plugin.hpp"

namespace {

using namespace lvo::image;

class BriskFrontend final : public lvo::sdk::FeatureFrontend {
 public:
  static constexpr const char* kName = "brisk";
  static constexpr const char* kVersion = "1.1.1";  // 1.1.1: faster detection, same keypoints
  static constexpr const char* kDescription =
      "BRISK features on valid pixels, grid-bucketed, Hamming kNN + ratio test / cross-check; seam-aware.";
  static std::vector<lvo::sdk::ParamSpec> parameters() { return brisk_param_specs(); }

  explicit BriskFrontend(const lvo::sdk::Params& params) : impl_(make_brisk_frontend(params)) {}

  void match(const lvo_frame_view& prev, const lvo_frame_view& cur, const lvo_motion_hint* hint,
             lvo_correspondences_2d_out& out) override {
    run_frontend(impl_, buffer_, prev, cur, hint, out);
  }
  void prepare(const lvo_frame_view& frame) override { impl_.prepare(to_frame_image(frame)); }
  void reset() override { impl_.reset(); }

 private:
  DescriptorFrontend impl_;
  CorrespondenceBuffer buffer_;
};

}  // namespace

LVO_PLUGIN_LIBRARY("frontend_brisk", lvo::sdk::describe<BriskFrontend>())
