#include "scan_input.hpp"

#include <string>

#include "lvo/sdk/plugin.hpp"

namespace lvo::image {

namespace {

struct ChannelInfo {
  const char* channel;     // name in the scan model
  const char* projector;   // plugin that reads it
  const char* suggestion;  // projectors to use instead when it is absent
};

ChannelInfo info(PhotonChannel channel) {
  switch (channel) {
    case PhotonChannel::kSignal: return {"signal", "intensity", "'reflectivity' or 'ambient'"};
    case PhotonChannel::kNearIr: return {"near_ir", "ambient", "'intensity' or 'reflectivity'"};
    case PhotonChannel::kReflectivity: return {"reflectivity", "reflectivity", "'intensity' or 'ambient'"};
  }
  return {"?", "?", "another"};
}

const uint16_t* channel_pointer(const lvo_scan_view& scan, PhotonChannel channel) {
  switch (channel) {
    case PhotonChannel::kSignal: return scan.signal;
    case PhotonChannel::kNearIr: return scan.near_ir;
    case PhotonChannel::kReflectivity: return scan.reflectivity;
  }
  return nullptr;
}

std::string profile_of(const lvo_scan_view& scan) {
  return scan.udp_profile && *scan.udp_profile ? scan.udp_profile : "unknown";
}

bool is_empty(const lvo_scan_view& scan) { return scan.height == 0 || scan.width == 0; }

}  // namespace

const char* projector_name(PhotonChannel channel) { return info(channel).projector; }

cv::Size checked_scan_size(const lvo_scan_view& scan) {
  if (scan.height < 0 || scan.width < 0)
    throw lvo::sdk::InvalidInput("scan has a negative size (" + std::to_string(scan.height) + " x " +
                                 std::to_string(scan.width) + ")");
  return {scan.width, scan.height};
}

const uint16_t* require_channel(const lvo_scan_view& scan, PhotonChannel channel) {
  const uint16_t* data = channel_pointer(scan, channel);
  if (data || is_empty(scan)) return data;
  const ChannelInfo i = info(channel);
  throw lvo::sdk::MissingChannel(std::string("projector '") + i.projector + "' needs the " + i.channel +
                                 " channel, but this scan (UDP profile " + profile_of(scan) +
                                 ") has none; use the " + i.suggestion + " projector instead");
}

const float* require_range(const lvo_scan_view& scan) {
  if (scan.range_m || is_empty(scan)) return scan.range_m;
  throw lvo::sdk::MissingChannel("projector 'range' needs the range channel, but this scan (UDP profile " +
                                 profile_of(scan) + ") has none; use the 'intensity', 'ambient' or "
                                 "'reflectivity' projector instead");
}

cv::Mat valid_return_mask(const lvo_scan_view& scan) {
  const cv::Size size = checked_scan_size(scan);
  cv::Mat mask(size, CV_8UC1, cv::Scalar(255));
  if (mask.empty()) return mask;
  if (scan.valid) {
    const cv::Mat valid(size, CV_8UC1, const_cast<uint8_t*>(scan.valid));
    mask.setTo(0, valid == 0);
  } else if (scan.range_m) {
    const cv::Mat range(size, CV_32FC1, const_cast<float*>(scan.range_m));
    mask.setTo(0, ~(range > 0.0f));
  }
  return mask;
}

}  // namespace lvo::image
