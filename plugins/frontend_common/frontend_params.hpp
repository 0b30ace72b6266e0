#pragma once
// Parameter schemas of the orb, brisk and klt frontends and their translation into algorithm
// configs; shared knobs (bucketing, mask erosion, matching) are declared once here.
#include <vector>

#include "descriptor_frontend.hpp"
#include "feature_detectors.hpp"
#include "klt_tracker.hpp"
#include "lvo/sdk/plugin.hpp"

namespace lvo::image {

std::vector<lvo::sdk::ParamSpec> orb_param_specs();
OrbConfig orb_config(const lvo::sdk::Params& params);

std::vector<lvo::sdk::ParamSpec> brisk_param_specs();
BriskConfig brisk_config(const lvo::sdk::Params& params);

/// max_features, bucketing, erosion and matching of orb / brisk.
DescriptorFrontendConfig descriptor_frontend_config(const lvo::sdk::Params& params);

std::vector<lvo::sdk::ParamSpec> klt_param_specs();
KltConfig klt_config(const lvo::sdk::Params& params);

/// The frontends exactly as the plugins build them from their parameters (BadParameter if the
/// algorithm rejects the combination).
DescriptorFrontend make_orb_frontend(const lvo::sdk::Params& params);
DescriptorFrontend make_brisk_frontend(const lvo::sdk::Params& params);
KltTracker make_klt_tracker(const lvo::sdk::Params& params);

}  // namespace lvo::image
