// Frontend "orb": FAST corners ranked by Harris, rotated BRIEF descriptors, Hamming matching.
// Detection runs on a wrap-padded image so corners at the 360-degree seam are found and matched.
#include <vector>

#include "frontend_params.hpp"
#include "frontend_plugin.hpp"

namespace {

using namespace lvo::image;

class OrbFrontend final : public lvo::sdk::FeatureFrontend {
 public:
  static constexpr const char* kName = "orb";
  static constexpr const char* kVersion = "1.1.0";
  static constexpr const char* kDescription =
      "ORB features on valid pixels, grid-bucketed, Hamming kNN + ratio test / cross-check; seam-aware.";
  static std::vector<lvo::sdk::ParamSpec> parameters() { return orb_param_specs(); }

  explicit OrbFrontend(const lvo::sdk::Params& params) : impl_(make_orb_frontend(params)) {}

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

LVO_PLUGIN_LIBRARY("frontend_orb", lvo::sdk::describe<OrbFrontend>())
