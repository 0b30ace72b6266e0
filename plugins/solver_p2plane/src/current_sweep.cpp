#include "lvo/p2plane/current_sweep.hpp"

#include <Eigen/Geometry>

namespace lvo::p2plane {

namespace {

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& rotvec) {
  const double angle = rotvec.norm();
  return angle > 1e-12 ? Eigen::AngleAxisd(angle, rotvec / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
}

}  // namespace

void CurrentSweep::set(const double applied[6], const int64_t* column_timestamp_ns, const int32_t* pixel_shift_by_row,
                       int height, int width) {
  active_ = false;
  if (applied == nullptr || column_timestamp_ns == nullptr || height <= 0 || width <= 0) return;
  w_ = Eigen::Vector3d(applied[0], applied[1], applied[2]);
  v_ = Eigen::Vector3d(applied[3], applied[4], applied[5]);
  if (!w_.allFinite() || !v_.allFinite()) return;
  width_ = width;
  shift_.assign(static_cast<std::size_t>(height), 0);
  if (pixel_shift_by_row)
    for (int r = 0; r < height; ++r) shift_[static_cast<std::size_t>(r)] = pixel_shift_by_row[r];
  tau_s_.resize(static_cast<std::size_t>(width));
  for (int m = 0; m < width; ++m)
    tau_s_[static_cast<std::size_t>(m)] = static_cast<double>(column_timestamp_ns[m] - column_timestamp_ns[0]) * 1e-9;
  active_ = true;
  set_correction(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
}

void CurrentSweep::transform_at(double tau_s, Eigen::Matrix3d& A, Eigen::Vector3d& b) const {
  const Eigen::Matrix3d R_new = exp_so3((w_ + dw_) * tau_s);
  A = R_new * exp_so3(w_ * tau_s).transpose();
  b = (v_ + dv_) * tau_s - A * (v_ * tau_s);
}

void CurrentSweep::set_correction(const Eigen::Vector3d& dw_rad_per_s, const Eigen::Vector3d& dv_m_per_s) {
  dw_ = dw_rad_per_s;
  dv_ = dv_m_per_s;
  if (!active_) return;
  A_.resize(tau_s_.size());
  b_.resize(tau_s_.size());
  for (std::size_t m = 0; m < tau_s_.size(); ++m) transform_at(tau_s_[m], A_[m], b_[m]);
}

std::size_t CurrentSweep::column(int row, int col) const {
  int m = (col - shift_[static_cast<std::size_t>(row)]) % width_;
  if (m < 0) m += width_;
  return static_cast<std::size_t>(m);
}

Eigen::Vector3d CurrentSweep::redo_at(const Eigen::Vector3d& p, double tau_s) const {
  if (!active_) return p;
  Eigen::Matrix3d A;
  Eigen::Vector3d b;
  transform_at(tau_s, A, b);
  return A * p + b;
}

}  // namespace lvo::p2plane
