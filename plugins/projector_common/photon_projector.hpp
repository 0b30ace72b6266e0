#pragma once
// The intensity / ambient / reflectivity projection: a uint16 photon channel of the scan ->
// (beam uniformity) -> percentile auto-exposure -> gamma -> U8 (-> CLAHE), plus the mask of
// pixels with a valid return.
#include <optional>

#include <opencv2/core.hpp>

#include "auto_exposure.hpp"
#include "beam_uniformity.hpp"
#include "scan_input.hpp"
#include "tone_mapping.hpp"

namespace lvo::image {

/// A projector's result: CV_8U image and CV_8U mask (255 = usable), both H x W of the scan.
struct ProjectedImage {
  cv::Mat image;
  cv::Mat mask;
};

struct PhotonProjectorConfig {
  AutoExposureConfig auto_exposure;
  ToneConfig tone;
  bool beam_uniformity = false;  ///< remove per-beam dark counts first (meant for near-IR)
};

class PhotonProjector {
 public:
  PhotonProjector(PhotonChannel channel, const PhotonProjectorConfig& config);

  /// Projects one scan; the result stays valid until the next call. Throws MissingChannel if
  /// the scan lacks the channel, InvalidInput on a malformed view.
  const ProjectedImage& project(const lvo_scan_view& scan);
  void reset();

 private:
  PhotonChannel channel_;
  PhotonProjectorConfig config_;
  AutoExposure auto_exposure_;
  std::optional<BeamUniformityCorrector> beam_uniformity_;
  ProjectedImage result_;
};

}  // namespace lvo::image
