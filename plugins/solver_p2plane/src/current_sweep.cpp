#include "lvo/p2plane/current_sweep.hpp"

#include <algorithm>

#include <cmath>

#include <Eigen/Geometry>

#include "lvo/geometry/rigid_motion.hpp"

namespace lvo::p2plane {

using geometry::exp_so3;

void CurrentSweep::set(const double applied[6], const double change[6], const int64_t* column_timestamp_ns,
                       const int32_t* pixel_shift_by_row, int height, int width) {
  active_ = false;
  if (applied == nullptr || column_timestamp_ns == nullptr || height <= 0 || width <= 0) return;
  w_ = Eigen::Vector3d(applied[0], applied[1], applied[2]);
  v_ = Eigen::Vector3d(applied[3], applied[4], applied[5]);
  cw_ = change ? Eigen::Vector3d(change[0], change[1], change[2]) : Eigen::Vector3d::Zero();
  cv_ = change ? Eigen::Vector3d(change[3], change[4], change[5]) : Eigen::Vector3d::Zero();
  if (!w_.allFinite() || !v_.allFinite() || !cw_.allFinite() || !cv_.allFinite()) return;
  width_ = width;
  shift_.assign(static_cast<std::size_t>(height), 0);
  if (pixel_shift_by_row)
    for (int r = 0; r < height; ++r) shift_[static_cast<std::size_t>(r)] = pixel_shift_by_row[r];
  tau_s_.resize(static_cast<std::size_t>(width));
  for (int m = 0; m < width; ++m)
    tau_s_[static_cast<std::size_t>(m)] = static_cast<double>(column_timestamp_ns[m] - column_timestamp_ns[0]) * 1e-9;
  sweep_s_ = *std::max_element(tau_s_.begin(), tau_s_.end());
  active_ = true;
  rotations_about(w_, R_applied_);
  set_correction(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
}

void CurrentSweep::rotations_about(const Eigen::Vector3d& angular_rad_per_s, std::vector<Eigen::Matrix3d>& R) const {
  // Exp(angular tau_m) for every column. All share one axis, so the product of the increments
  // between consecutive columns is exact; the increment is recomputed only when the column
  // spacing changes (it is uniform up to the nanosecond rounding of the timestamps).
  R.resize(tau_s_.size());
  if (tau_s_.empty()) return;
  if (cw_.squaredNorm() > 0.0) {  // the axis changes from column to column
    for (std::size_t m = 0; m < tau_s_.size(); ++m) R[m] = exp_so3(angular_rad_per_s * tau_s_[m] + cw_ * bend_s2(tau_s_[m]));
    return;
  }
  R[0] = exp_so3(angular_rad_per_s * tau_s_[0]);
  double last_step_s = -1.0;
  Eigen::Matrix3d increment = Eigen::Matrix3d::Identity();
  for (std::size_t m = 1; m < tau_s_.size(); ++m) {
    const double step_s = tau_s_[m] - tau_s_[m - 1];
    if (std::abs(step_s - last_step_s) > 1e-9) {
      increment = exp_so3(angular_rad_per_s * step_s);
      last_step_s = step_s;
    }
    R[m] = increment * R[m - 1];
  }
}

void CurrentSweep::set_correction(const Eigen::Vector3d& dw_rad_per_s, const Eigen::Vector3d& dv_m_per_s) {
  dw_ = dw_rad_per_s;
  dv_ = dv_m_per_s;
  if (!active_) return;
  rotations_about(w_ + dw_, A_);
  b_.resize(tau_s_.size());
  for (std::size_t m = 0; m < tau_s_.size(); ++m) {
    A_[m] = A_[m] * R_applied_[m].transpose();  // Exp((w + dw) tau) Exp(w tau)^-1
    const Eigen::Vector3d bend = cv_ * bend_s2(tau_s_[m]);
    b_[m] = (v_ + dv_) * tau_s_[m] + bend - A_[m] * (v_ * tau_s_[m] + bend);
  }
}

std::size_t CurrentSweep::column(int row, int col) const {
  int m = (col - shift_[static_cast<std::size_t>(row)]) % width_;
  if (m < 0) m += width_;
  return static_cast<std::size_t>(m);
}

Eigen::Vector3d CurrentSweep::redo_at(const Eigen::Vector3d& p, double tau_s) const {
  if (!active_) return p;
  // The transform of the column fired nearest in time (columns are 0.1 ms apart): cheaper than
  // two exponentials per feature and iteration, and within a column's motion of exact.
  const auto it = std::lower_bound(tau_s_.begin(), tau_s_.end(), tau_s);
  std::size_t m = static_cast<std::size_t>(it - tau_s_.begin());
  if (m == tau_s_.size() || (m > 0 && tau_s - tau_s_[m - 1] < tau_s_[m] - tau_s)) m = m == 0 ? 0 : m - 1;
  return A_[m] * p + b_[m];
}

}  // namespace lvo::p2plane
