// Frontend "klt": corners tracked with pyramidal Lucas-Kanade across many frames (tracks live
// in the instance), forward-backward verified, re-detected when too few survive; seam-aware.
#include <vector>

#include "frontend_params.hpp"
#include "frontend_plugin.hpp"

namespace {

using namespace lvo::image;

class KltFrontend final : public lvo::sdk::FeatureFrontend {
 public:
  static constexpr const char* kName = "klt";
  static constexpr const char* kVersion = "1.1.0";
  static constexpr const char* kDescription =
      "Shi-Tomasi corners tracked by pyramidal LK across frames with forward-backward check; seam-aware.";
  static std::vector<lvo::sdk::ParamSpec> parameters() { return klt_param_specs(); }

  explicit KltFrontend(const lvo::sdk::Params& params) : impl_(make_klt_tracker(params)) {}

  void match(const lvo_frame_view& prev, const lvo_frame_view& cur, const lvo_motion_hint* hint,
             lvo_correspondences_2d_out& out) override {
    run_frontend(impl_, buffer_, prev, cur, hint, out);
  }
  void prepare(const lvo_frame_view& frame) override { impl_.prepare(to_frame_image(frame)); }
  void reset() override { impl_.reset(); }

 private:
  KltTracker impl_;
  CorrespondenceBuffer buffer_;
};

}  // namespace

LVO_PLUGIN_LIBRARY("frontend_klt", lvo::sdk::describe<KltFrontend>())
