#pragma once
// The ABI face shared by the intensity, ambient and reflectivity plugins: they differ only in
// the channel they read, their name and their parameter defaults.
#include <vector>

#include "lvo/sdk/opencv.hpp"
#include "lvo/sdk/plugin.hpp"
#include "photon_projector.hpp"
#include "projector_params.hpp"

namespace lvo::image {

template <PhotonChannel kChannel>
class PhotonProjectorPlugin : public lvo::sdk::Projector {
 public:
  static std::vector<lvo::sdk::ParamSpec> parameters() { return photon_projector_param_specs(kChannel); }

  explicit PhotonProjectorPlugin(const lvo::sdk::Params& params)
      : impl_(make_photon_projector(params, kChannel)) {}

  void project(const lvo_scan_view& scan, lvo_image_view& image, lvo_image_view& mask) override {
    const ProjectedImage& result = impl_.project(scan);
    image = lvo::sdk::view_of(result.image);
    mask = lvo::sdk::view_of(result.mask);
  }

  void reset() override { impl_.reset(); }

 private:
  PhotonProjector impl_;
};

}  // namespace lvo::image
