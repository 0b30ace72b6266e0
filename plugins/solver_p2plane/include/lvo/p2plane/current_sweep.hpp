#pragma once
// The current scan's sweep velocity, estimated with the pose (continuous time). The host deskewed
// the current scan with a guess (applied angular w, linear v; abi.h deskew_velocity_cur); what
// the guess missed bends the points fired late in the sweep. For a correction (dw, dv) a point
// fired tau s into the sweep is redone exactly as the host will redo it:
//   p_raw = Exp(w tau)^-1 (p - v tau),   p' = Exp((w + dw) tau) p_raw + (v + dv) tau,
// i.e. p' = A(tau) p + b(tau), precomputed per staggered column (all beams of a column fire
// together). The correction is reported back (lvo_pose_out.sweep_velocity_correction). A change of
// the velocity within the sweep the host applied (abi.h deskew_change_cur, adds c * b with
// b = tau (tau - D) / 2 to the rotation vector and translation) is kept as it is.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "lvo/p2plane/sweep_timing.hpp"

namespace lvo::p2plane {

class CurrentSweep {
 public:
  /// applied = (angular rad/s, linear m/s); change = its change within the sweep (rad/s^2,
  /// m/s^2) or null; column_timestamp_ns: W entries by staggered column; pixel_shift_by_row: H
  /// entries or null. Inactive without timestamps.
  void set(const double applied[6], const double change[6], const int64_t* column_timestamp_ns,
           const int32_t* pixel_shift_by_row, int height, int width);
  void clear() { active_ = false; }
  bool active() const { return active_; }

  /// Recomputes the per-column transforms for correction (dw rad/s, dv m/s).
  void set_correction(const Eigen::Vector3d& dw_rad_per_s, const Eigen::Vector3d& dv_m_per_s);
  const Eigen::Vector3d& angular_correction() const { return dw_; }
  const Eigen::Vector3d& linear_correction() const { return dv_; }

  /// Staggered column and firing time (s after the scan time) of destaggered pixel (row, col).
  std::size_t column(int row, int col) const { return timing_.column(row, col); }
  double tau_s(std::size_t column) const { return timing_.tau_s(column); }
  /// Firing time of the last column.
  double duration_s() const { return timing_.duration_s(); }

  /// p (deskewed with the applied velocity) redone with applied + correction.
  Eigen::Vector3d redo(const Eigen::Vector3d& p, std::size_t column) const { return A_[column] * p + b_[column]; }
  /// The same at any firing time (feature points): redo(p, nearest_column(tau_s)).
  Eigen::Vector3d redo_at(const Eigen::Vector3d& p, double tau_s) const;
  /// The staggered column fired nearest in time to tau_s (what redo_at uses).
  std::size_t nearest_column(double tau_s) const;
  /// The translation of the point fired at tau: p' minus this is the rotated raw point, which the
  /// rotation Jacobian needs.
  Eigen::Vector3d linear_part(double tau_s) const {
    return (applied_.linear_m_per_s + dv_) * tau_s + applied_.linear_change_m_per_s2 * timing_.bend_s2(tau_s);
  }
  /// linear_part(tau_s(column)), kept per column for the current correction.
  const Eigen::Vector3d& linear_part_of_column(std::size_t column) const { return linear_part_[column]; }

 private:
  /// Exp(angular * tau_m + change * b(tau_m)) for every staggered column m.
  void rotations_about(const Eigen::Vector3d& angular_rad_per_s, std::vector<Eigen::Matrix3d>& R) const;

  bool active_ = false;
  SweepTiming timing_;
  SweepMotion applied_;  ///< what the host deskewed with
  Eigen::Vector3d dw_ = Eigen::Vector3d::Zero(), dv_ = Eigen::Vector3d::Zero();
  std::vector<Eigen::Matrix3d> R_applied_;  ///< the applied rotation of every staggered column
  bool corrected_ = false;  ///< A_, b_ hold the transforms of dw_, dv_
  std::vector<Eigen::Vector3d> bend_m_, applied_shift_m_;  ///< per column: change * b(tau), v tau + that
  std::vector<Eigen::Matrix3d> A_;
  std::vector<Eigen::Vector3d> b_;
  std::vector<Eigen::Vector3d> linear_part_;
};

}  // namespace lvo::p2plane
