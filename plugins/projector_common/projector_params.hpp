#pragma once
// Parameter schemas of the four projectors and their translation into algorithm configs. Shared
// so that every projector names and bounds the same knob the same way.
#include <vector>

#include "lvo/sdk/plugin.hpp"
#include "photon_projector.hpp"
#include "range_projector.hpp"

namespace lvo::image {

std::vector<lvo::sdk::ParamSpec> photon_projector_param_specs(PhotonChannel channel);
PhotonProjectorConfig photon_projector_config(const lvo::sdk::Params& params, PhotonChannel channel);

std::vector<lvo::sdk::ParamSpec> range_projector_param_specs();
RangeProjectorConfig range_projector_config(const lvo::sdk::Params& params);

/// The projectors exactly as the plugins build them from their parameters (BadParameter if the
/// algorithm rejects the combination).
PhotonProjector make_photon_projector(const lvo::sdk::Params& params, PhotonChannel channel);
RangeProjector make_range_projector(const lvo::sdk::Params& params);

}  // namespace lvo::image
