// Projector "intensity": the signal (return strength) channel as an auto-exposed, sqrt-mapped
// U8 image. The richest texture on most Ouster profiles; absent on RNG15_RFL8_NIR8.
#include "photon_projector_plugin.hpp"

namespace {

struct IntensityProjector final : lvo::image::PhotonProjectorPlugin<lvo::image::PhotonChannel::kSignal> {
  static constexpr const char* kName = "intensity";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "Signal channel -> percentile auto-exposure -> gamma -> U8 image; mask = valid returns.";
  using PhotonProjectorPlugin::PhotonProjectorPlugin;
};

}  // namespace

LVO_PLUGIN_LIBRARY("projector_intensity", lvo::sdk::describe<IntensityProjector>())
