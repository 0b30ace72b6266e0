#include "lvo/p2plane/sweep_undo.hpp"

#include "lvo/geometry/rigid_motion.hpp"

namespace lvo::p2plane {

void SweepUndo::set(const double velocity[6], const double change[6], const int64_t* column_timestamp_ns,
                    const int32_t* pixel_shift_by_row, int height, int width) {
  active_ = false;
  SweepMotion motion;
  if (!motion.read(velocity, change) || motion.is_zero()) return;
  if (!timing_.set(column_timestamp_ns, pixel_shift_by_row, height, width)) return;
  R_scan_column_.resize(static_cast<std::size_t>(width));
  t_scan_column_.resize(static_cast<std::size_t>(width));
  for (std::size_t m = 0; m < static_cast<std::size_t>(width); ++m) {
    const double tau_s = timing_.tau_s(m), bend_s2 = timing_.bend_s2(tau_s);
    R_scan_column_[m] =
        geometry::exp_so3(motion.angular_rad_per_s * tau_s + motion.angular_change_rad_per_s2 * bend_s2).cast<float>();
    t_scan_column_[m] = (motion.linear_m_per_s * tau_s + motion.linear_change_m_per_s2 * bend_s2).cast<float>();
  }
  active_ = true;
}

}  // namespace lvo::p2plane
