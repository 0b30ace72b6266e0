// Projector "reflectivity": the calibrated reflectivity channel, which unlike signal does not
// fall off with range, so the same surface looks alike from frame to frame.
#include "photon_projector_plugin.hpp"

namespace {

struct ReflectivityProjector final
    : lvo::image::PhotonProjectorPlugin<lvo::image::PhotonChannel::kReflectivity> {
  static constexpr const char* kName = "reflectivity";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "Reflectivity channel -> percentile auto-exposure -> gamma -> U8 image; mask = valid returns.";
  using PhotonProjectorPlugin::PhotonProjectorPlugin;
};

}  // namespace

LVO_PLUGIN_LIBRARY("projector_reflectivity", lvo::sdk::describe<ReflectivityProjector>())
