#pragma once
// The range projection: range -> fixed log / inverse curve -> gamma -> U8 (-> CLAHE); the mask
// keeps valid returns within [min_range_m, max_range_m].
#include "photon_projector.hpp"
#include "range_mapping.hpp"

namespace lvo::image {

struct RangeProjectorConfig {
  RangeMappingConfig mapping;
  ToneConfig tone{1.0, false, 2.0, 32};
};

class RangeProjector {
 public:
  explicit RangeProjector(const RangeProjectorConfig& config);

  /// Projects one scan; the result stays valid until the next call.
  const ProjectedImage& project(const lvo_scan_view& scan);

 private:
  RangeProjectorConfig config_;
  ProjectedImage result_;
};

}  // namespace lvo::image
