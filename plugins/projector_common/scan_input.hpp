#pragma once
// The projectors' side of the ABI input: checks an lvo_scan_view and turns what is missing into
// the errors the host reports (MissingChannel naming the profile and a projector that works).
#include <opencv2/core.hpp>

#include "lvo/sdk/abi.h"

namespace lvo::image {

/// Which uint16 channel of the scan a photon projector reads.
enum class PhotonChannel { kSignal, kNearIr, kReflectivity };

/// H and W of the scan; throws InvalidInput on negative sizes.
cv::Size checked_scan_size(const lvo_scan_view& scan);

/// The channel's pixels, or throws MissingChannel ("projector 'intensity' needs the signal
/// channel, but this scan (UDP profile RNG15_RFL8_NIR8) has none; use the 'reflectivity' or
/// 'ambient' projector instead").
const uint16_t* require_channel(const lvo_scan_view& scan, PhotonChannel channel);

/// The range channel, or MissingChannel.
const float* require_range(const lvo_scan_view& scan);

/// CV_8U H x W, 255 where the scan has a valid return: scan.valid when present, else range > 0,
/// else every pixel (a source that provides neither says nothing is invalid).
cv::Mat valid_return_mask(const lvo_scan_view& scan);

/// Name of the projector that reads `channel` ("intensity", "ambient", "reflectivity").
const char* projector_name(PhotonChannel channel);

}  // namespace lvo::image
