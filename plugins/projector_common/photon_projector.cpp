#include "photon_projector.hpp"

namespace lvo::image {

PhotonProjector::PhotonProjector(PhotonChannel channel, const PhotonProjectorConfig& config)
    : channel_(channel), config_(config), auto_exposure_(config.auto_exposure) {
  if (config_.beam_uniformity) beam_uniformity_.emplace();
  // Validate the tone settings now rather than on the first scan.
  tone_map_to_u8(cv::Mat(1, 1, CV_32FC1, cv::Scalar(0.5f)), config_.tone);
}

void PhotonProjector::reset() {
  auto_exposure_.reset();
  if (beam_uniformity_) beam_uniformity_->reset();
}

const ProjectedImage& PhotonProjector::project(const lvo_scan_view& scan) {
  const cv::Size size = checked_scan_size(scan);
  const uint16_t* channel = require_channel(scan, channel_);
  result_.mask = valid_return_mask(scan);
  if (size.area() == 0) {
    result_.image = cv::Mat(size, CV_8UC1);
    return result_;
  }
  cv::Mat photons;
  cv::Mat(size, CV_16UC1, const_cast<uint16_t*>(channel)).convertTo(photons, CV_32F);
  // Dark counts are a property of the detector, not of the return, so all pixels inform them
  // (as in the SDK); exposure statistics only use the pixels a frontend may pick.
  if (beam_uniformity_) beam_uniformity_->apply(photons);
  auto_exposure_.apply(photons, result_.mask);
  result_.image = tone_map_to_u8(photons, config_.tone);
  return result_;
}

}  // namespace lvo::image
