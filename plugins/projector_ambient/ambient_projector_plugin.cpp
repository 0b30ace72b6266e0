// Projector "ambient": the near-IR (passive sunlight) channel. Per-beam dark counts are removed
// first (BeamUniformityCorrector), otherwise every row boundary becomes an edge.
#include "photon_projector_plugin.hpp"

namespace {

struct AmbientProjector final : lvo::image::PhotonProjectorPlugin<lvo::image::PhotonChannel::kNearIr> {
  static constexpr const char* kName = "ambient";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "Near-IR channel -> beam uniformity -> percentile auto-exposure -> gamma -> U8 image; mask = valid returns.";
  using PhotonProjectorPlugin::PhotonProjectorPlugin;
};

}  // namespace

LVO_PLUGIN_LIBRARY("projector_ambient", lvo::sdk::describe<AmbientProjector>())
