#include "lvo/p2plane/current_sweep.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "lvo/geometry/rigid_motion.hpp"

namespace lvo::p2plane {

using geometry::exp_so3;

void CurrentSweep::set(const double applied[6], const double change[6], const int64_t* column_timestamp_ns,
                       const int32_t* pixel_shift_by_row, int height, int width) {
  active_ = false;
  corrected_ = false;
  if (!applied_.read(applied, change) || !timing_.set(column_timestamp_ns, pixel_shift_by_row, height, width)) return;
  active_ = true;
  rotations_about(applied_.angular_rad_per_s, R_applied_);
  const std::vector<double>& tau_s = timing_.tau_s_by_column();
  bend_m_.resize(tau_s.size());
  applied_shift_m_.resize(tau_s.size());
  for (std::size_t m = 0; m < tau_s.size(); ++m) {
    bend_m_[m] = applied_.linear_change_m_per_s2 * timing_.bend_s2(tau_s[m]);
    applied_shift_m_[m] = applied_.linear_m_per_s * tau_s[m] + bend_m_[m];
  }
  set_correction(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
}

void CurrentSweep::rotations_about(const Eigen::Vector3d& angular_rad_per_s, std::vector<Eigen::Matrix3d>& R) const {
  // Exp(angular tau_m) for every column. All share one axis, so the product of the increments
  // between consecutive columns is exact; the increment is recomputed only when the column
  // spacing changes (it is uniform up to the nanosecond rounding of the timestamps).
  const std::vector<double>& tau_s = timing_.tau_s_by_column();
  const Eigen::Vector3d& change = applied_.angular_change_rad_per_s2;
  R.resize(tau_s.size());
  if (tau_s.empty()) return;
  if (change.squaredNorm() > 0.0) {  // the axis changes from column to column
    for (std::size_t m = 0; m < tau_s.size(); ++m)
      R[m] = exp_so3(angular_rad_per_s * tau_s[m] + change * timing_.bend_s2(tau_s[m]));
    return;
  }
  R[0] = exp_so3(angular_rad_per_s * tau_s[0]);
  double last_step_s = -1.0;
  Eigen::Matrix3d increment = Eigen::Matrix3d::Identity();
  // The spacings take a handful of distinct values (the nanosecond rounding alternates), so the
  // increments already computed are looked up by their exact spacing instead of recomputed (the
  // same argument gives the same matrix: results unchanged, a few exponentials instead of ~300).
  constexpr std::size_t kCached = 16;
  std::array<double, kCached> cached_step_s;
  std::array<Eigen::Matrix3d, kCached> cached_increment;
  std::size_t cached = 0, next_slot = 0;
  for (std::size_t m = 1; m < tau_s.size(); ++m) {
    const double step_s = tau_s[m] - tau_s[m - 1];
    if (std::abs(step_s - last_step_s) > 1e-9) {
      std::size_t hit = 0;
      while (hit < cached && !(cached_step_s[hit] == step_s)) ++hit;
      if (hit < cached) {
        increment = cached_increment[hit];
      } else {
        increment = exp_so3(angular_rad_per_s * step_s);
        cached_step_s[next_slot] = step_s;
        cached_increment[next_slot] = increment;
        next_slot = (next_slot + 1) % kCached;
        cached = std::min(cached + 1, kCached);
      }
      last_step_s = step_s;
    }
    R[m] = increment * R[m - 1];
  }
}

void CurrentSweep::set_correction(const Eigen::Vector3d& dw_rad_per_s, const Eigen::Vector3d& dv_m_per_s) {
  // The same correction again (the solver starts from zero, which set() already computed):
  // the transforms are those already there.
  if (active_ && corrected_ && dw_rad_per_s == dw_ && dv_m_per_s == dv_) return;
  dw_ = dw_rad_per_s;
  dv_ = dv_m_per_s;
  if (!active_) return;
  rotations_about(applied_.angular_rad_per_s + dw_, A_);
  const std::vector<double>& tau_s = timing_.tau_s_by_column();
  const Eigen::Vector3d& v = applied_.linear_m_per_s;
  b_.resize(tau_s.size());
  linear_part_.resize(tau_s.size());
  for (std::size_t m = 0; m < tau_s.size(); ++m) {
    A_[m] = A_[m] * R_applied_[m].transpose();  // Exp((w + dw) tau) Exp(w tau)^-1
    b_[m] = (v + dv_) * tau_s[m] + bend_m_[m] - A_[m] * applied_shift_m_[m];
    linear_part_[m] = linear_part(tau_s[m]);
  }
  corrected_ = true;
}

std::size_t CurrentSweep::nearest_column(double tau_s) const {
  const std::vector<double>& taus = timing_.tau_s_by_column();
  const auto it = std::lower_bound(taus.begin(), taus.end(), tau_s);
  std::size_t m = static_cast<std::size_t>(it - taus.begin());
  if (m == taus.size() || (m > 0 && tau_s - taus[m - 1] < taus[m] - tau_s)) m = m == 0 ? 0 : m - 1;
  return m;
}

Eigen::Vector3d CurrentSweep::redo_at(const Eigen::Vector3d& p, double tau_s) const {
  if (!active_) return p;
  // The transform of the column fired nearest in time (columns are 0.1 ms apart): cheaper than
  // two exponentials per feature and iteration, and within a column's motion of exact.
  const std::size_t m = nearest_column(tau_s);
  return A_[m] * p + b_[m];
}

}  // namespace lvo::p2plane
