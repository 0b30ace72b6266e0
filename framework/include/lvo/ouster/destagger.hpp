#pragma once
// Staggered (column = firing time) <-> destaggered (column = azimuth) images, FORMATS.md 3.5:
// D[u][(v + shift[u]) mod W] = S[u][v]. Works for any element type and channel count.
#include <cstddef>
#include <span>
#include <vector>

namespace lvo::ouster {

/// Destaggered column of staggered column v in row u (the inverse is v - shift).
inline int destaggered_column(int v, int shift, int width) {
  int c = (v + shift) % width;
  return c < 0 ? c + width : c;
}

/// Copies an H x W x channels staggered image into a destaggered one (inverse = true: back).
/// `shifts` has H entries; `in` and `out` hold H*W*channels elements and must not alias.
template <typename T>
void destagger(std::span<const T> in, std::span<T> out, int height, int width, std::span<const int> shifts,
               int channels = 1, bool inverse = false) {
  const auto W = static_cast<std::size_t>(width), C = static_cast<std::size_t>(channels);
  for (int u = 0; u < height && static_cast<std::size_t>(u) < shifts.size(); ++u) {
    const int shift = inverse ? -shifts[u] : shifts[u];
    const std::size_t row = static_cast<std::size_t>(u) * W;
    for (int v = 0; v < width; ++v) {
      const auto dst = (row + static_cast<std::size_t>(destaggered_column(v, shift, width))) * C;
      const auto src = (row + static_cast<std::size_t>(v)) * C;
      for (std::size_t k = 0; k < C; ++k) out[dst + k] = in[src + k];
    }
  }
}

/// Convenience: returns the destaggered copy of a single-channel image (empty stays empty).
template <typename T>
std::vector<T> destaggered(const std::vector<T>& in, int height, int width, std::span<const int> shifts) {
  if (in.empty()) return {};
  std::vector<T> out(in.size());
  destagger<T>(in, out, height, width, shifts);
  return out;
}

}  // namespace lvo::ouster
