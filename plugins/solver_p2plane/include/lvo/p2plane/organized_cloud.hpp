#pragma once
// Non-owning view of an organized, destaggered scan (abi.h lvo_scan_view layout: pixel (row, col)
// at index row * width + col, row 0 = top beam, column 0 behind the sensor, azimuth decreasing
// with the column). Plain pointers so the algorithm needs no ABI type.
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

namespace lvo::p2plane {

struct OrganizedCloud {
  int height = 0;
  int width = 0;
  const float* xyz_m = nullptr;    ///< H*W*3, sensor frame, metres
  const float* range_m = nullptr;  ///< H*W, metres; may be null (then |xyz| is used)
  const uint8_t* valid = nullptr;  ///< H*W, non-zero = return

  bool usable() const { return height > 0 && width > 0 && xyz_m != nullptr && valid != nullptr; }
  std::size_t size() const { return static_cast<std::size_t>(height) * static_cast<std::size_t>(width); }
  std::size_t index(int row, int col) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col);
  }
  /// Columns wrap around (360 deg scan); rows do not.
  int wrap_col(int col) const { return col < 0 ? col + width : (col >= width ? col - width : col); }
  bool is_valid(std::size_t i) const { return valid[i] != 0; }
  Eigen::Vector3f point(std::size_t i) const { return {xyz_m[3 * i], xyz_m[3 * i + 1], xyz_m[3 * i + 2]}; }
  float range(std::size_t i) const { return range_m ? range_m[i] : point(i).norm(); }
};

}  // namespace lvo::p2plane
