#pragma once
// Constant-velocity motion model: predicts the next step from the last estimated one, scaled by
// the time between scans. Used as a hint for the stages and as the fallback of a failed step.
#include <optional>

#include <Eigen/Core>

namespace lvo {

class ConstantVelocity {
 public:
  /// Record an accepted step T_prev_cur that took dt_s seconds.
  void update(const Eigen::Matrix4d& T_prev_cur, double dt_s);
  /// The predicted step for a scan dt_s after the previous one; nullopt before any update.
  std::optional<Eigen::Matrix4d> predict(double dt_s) const;
  void reset() { has_velocity_ = false; }

 private:
  bool has_velocity_ = false;
  Eigen::Vector3d omega_rad_per_s_ = Eigen::Vector3d::Zero();  // rotation vector rate
  Eigen::Vector3d velocity_m_per_s_ = Eigen::Vector3d::Zero();
};

}  // namespace lvo
