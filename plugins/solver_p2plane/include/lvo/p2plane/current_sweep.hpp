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
  std::size_t column(int row, int col) const;
  double tau_s(std::size_t column) const { return tau_s_[column]; }
  /// Firing time of the last column.
  double duration_s() const { return tau_s_.empty() ? 0.0 : tau_s_.back(); }

  /// p (deskewed with the applied velocity) redone with applied + correction.
  Eigen::Vector3d redo(const Eigen::Vector3d& p, std::size_t column) const { return A_[column] * p + b_[column]; }
  /// The same at any firing time (feature points).
  Eigen::Vector3d redo_at(const Eigen::Vector3d& p, double tau_s) const;
  /// The translation of the point fired at tau: p' minus this is the rotated raw point, which the
  /// rotation Jacobian needs.
  Eigen::Vector3d linear_part(double tau_s) const { return (v_ + dv_) * tau_s + cv_ * bend_s2(tau_s); }

 private:
  double bend_s2(double tau_s) const { return 0.5 * tau_s * (tau_s - sweep_s_); }
  /// Exp(angular * tau_m + change * b(tau_m)) for every staggered column m.
  void rotations_about(const Eigen::Vector3d& angular_rad_per_s, std::vector<Eigen::Matrix3d>& R) const;

  bool active_ = false;
  int width_ = 0;
  Eigen::Vector3d w_ = Eigen::Vector3d::Zero(), v_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d dw_ = Eigen::Vector3d::Zero(), dv_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d cw_ = Eigen::Vector3d::Zero(), cv_ = Eigen::Vector3d::Zero();  ///< applied change
  double sweep_s_ = 0.0;  ///< D: the last column's firing time
  std::vector<int> shift_;
  std::vector<double> tau_s_;
  std::vector<Eigen::Matrix3d> R_applied_;  ///< Exp(w tau_m)
  std::vector<Eigen::Matrix3d> A_;
  std::vector<Eigen::Vector3d> b_;
};

}  // namespace lvo::p2plane
