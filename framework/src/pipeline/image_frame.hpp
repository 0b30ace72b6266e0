#pragma once
// A host-owned copy of a projector's output. Plugin outputs are only valid until the plugin's
// next call, but the frontend needs the previous scan's image too.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "lvo/errors.hpp"
#include "lvo/sdk/abi.h"

namespace lvo {

class ImageFrame {
 public:
  bool valid() const { return frame_id_ != 0; }
  /// Not a frame any more, but the buffers stay allocated for the next assign().
  void invalidate() { frame_id_ = 0; }

  /// Copies image and mask; checks the projector's contract (scan-sized, known format).
  void assign(const lvo_image_view& image, const lvo_image_view& mask, uint64_t frame_id, int64_t timestamp_ns,
              const std::string& node, int scan_height, int scan_width) {
    const std::string who = "projector node '" + node + "'";
    if (image.width != scan_width || image.height != scan_height || mask.width != scan_width || mask.height != scan_height)
      throw PluginError(who + ": image/mask must have the scan's size " + std::to_string(scan_height) + "x" +
                        std::to_string(scan_width) + ", got " + std::to_string(image.height) + "x" +
                        std::to_string(image.width) + " / " + std::to_string(mask.height) + "x" + std::to_string(mask.width));
    const size_t bpp = bytes_per_pixel(image.format);
    if (bpp == 0) throw PluginError(who + ": unknown image pixel format " + std::to_string(image.format));
    if (mask.format != LVO_PIXEL_U8) throw PluginError(who + ": the mask must be U8");
    copy_rows(image, bpp, pixels_);
    copy_rows(mask, 1, mask_);
    format_ = image.format;
    width_ = image.width;
    height_ = image.height;
    bpp_ = bpp;
    frame_id_ = frame_id;
    timestamp_ns_ = timestamp_ns;
  }

  /// View for a frontend call; `scan` is the scan this image was projected from.
  lvo_frame_view view(const lvo_scan_view* scan) const {
    lvo_frame_view f{};
    f.struct_size = sizeof(lvo_frame_view);
    f.frame_id = frame_id_;
    f.timestamp_ns = timestamp_ns_;
    f.image = lvo_image_view{sizeof(lvo_image_view), width_, height_, static_cast<int32_t>(width_ * bpp_), format_,
                             pixels_.data()};
    f.mask = lvo_image_view{sizeof(lvo_image_view), width_, height_, width_, LVO_PIXEL_U8, mask_.data()};
    f.scan = scan;
    return f;
  }

 private:
  static size_t bytes_per_pixel(lvo_pixel_format f) {
    return f == LVO_PIXEL_U8 ? 1 : f == LVO_PIXEL_U16 ? 2 : f == LVO_PIXEL_F32 ? 4 : 0;
  }
  static void copy_rows(const lvo_image_view& v, size_t bpp, std::vector<uint8_t>& out) {
    const size_t row_bytes = static_cast<size_t>(v.width) * bpp;
    out.resize(row_bytes * static_cast<size_t>(v.height));  // reuses capacity: no per-scan allocation
    if (out.empty()) return;
    if (!v.data || v.stride_bytes < static_cast<int32_t>(row_bytes)) throw PluginError("projector returned null data or a stride smaller than a row");
    for (int r = 0; r < v.height; ++r)
      std::memcpy(out.data() + r * row_bytes, static_cast<const uint8_t*>(v.data) + static_cast<size_t>(r) * v.stride_bytes, row_bytes);
  }

  std::vector<uint8_t> pixels_, mask_;
  lvo_pixel_format format_ = LVO_PIXEL_U8;
  int32_t width_ = 0, height_ = 0;
  size_t bpp_ = 1;
  uint64_t frame_id_ = 0;
  int64_t timestamp_ns_ = 0;
};

}  // namespace lvo
