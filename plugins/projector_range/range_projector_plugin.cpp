// Projector "range": depth as a grey image through a fixed log or inverse curve (no temporal
// state: a fixed curve is already consistent across frames). Texture-free surfaces still show
// their geometry here, which is what makes it useful when the photon channels are flat.
#include <vector>

#include "lvo/sdk/opencv.hpp"
#include "lvo/sdk/plugin.hpp"
#include "projector_params.hpp"
#include "range_projector.hpp"

namespace {

class RangeProjectorPlugin final : public lvo::sdk::Projector {
 public:
  static constexpr const char* kName = "range";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "Range -> log or inverse curve over [min_range_m, max_range_m] -> U8 image; mask = returns in that interval.";
  static std::vector<lvo::sdk::ParamSpec> parameters() { return lvo::image::range_projector_param_specs(); }

  explicit RangeProjectorPlugin(const lvo::sdk::Params& params)
      : impl_(lvo::image::make_range_projector(params)) {}

  void project(const lvo_scan_view& scan, lvo_image_view& image, lvo_image_view& mask) override {
    const lvo::image::ProjectedImage& result = impl_.project(scan);
    image = lvo::sdk::view_of(result.image);
    mask = lvo::sdk::view_of(result.mask);
  }

 private:
  lvo::image::RangeProjector impl_;
};

}  // namespace

LVO_PLUGIN_LIBRARY("projector_range", lvo::sdk::describe<RangeProjectorPlugin>())
