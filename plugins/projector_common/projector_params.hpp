#pragma once
// Parameter schemas of the four projectors and their translation into algorithm configs. Shared
// so that every projector names and bounds the same knob the same way.
#include <utility>
#include <vector>

#include "lvo/sdk/plugin.hpp"
#include "photon_projector.hpp"
#include "range_projector.hpp"

namespace lvo::image {

std::vector<lvo::sdk::ParamSpec> photon_projector_param_specs(PhotonChannel channel);
PhotonProjectorConfig photon_projector_config(const lvo::sdk::Params& params, PhotonChannel channel);

std::vector<lvo::sdk::ParamSpec> range_projector_param_specs();
RangeProjectorConfig range_projector_config(const lvo::sdk::Params& params);

/// Builds an algorithm object, reporting a config it rejects as BadParameter.
template <class T, class... Args>
T make_checked(Args&&... args) {
  try {
    return T(std::forward<Args>(args)...);
  } catch (const std::invalid_argument& e) {
    throw lvo::sdk::BadParameter(e.what());
  }
}

}  // namespace lvo::image
