// Per-step error, the seed's Table 4.1 (docs/METRICS.md "Per-step error").
#include <cmath>

#include "lvo/errors.hpp"
#include "lvo/eval/metrics.hpp"

namespace lvo::eval {

StepErrors compute_step_errors(const Poses& T_world_gt, const Poses& T_world_est, const std::vector<double>& time_s) {
  if (T_world_gt.size() != T_world_est.size() || time_s.size() != T_world_gt.size())
    throw InputError("step errors: GT, estimate and times must have the same length");
  StepErrors s;
  for (size_t i = 0; i + 1 < T_world_gt.size(); ++i) {
    const Eigen::Matrix4d dQ = relative_pose(T_world_gt[i], T_world_gt[i + 1]);
    const Eigen::Matrix4d dP = relative_pose(T_world_est[i], T_world_est[i + 1]);
    const Eigen::Matrix4d E = relative_pose(dQ, dP);  // (Q_i^-1 Q_{i+1})^-1 (P_i^-1 P_{i+1})
    const Eigen::Vector3d t = E.topRightCorner<3, 1>();
    const Eigen::Vector3d rpy = roll_pitch_yaw_deg(E.topLeftCorner<3, 3>());
    s.time_s.push_back(time_s[i + 1]);
    s.components.push_back({t.x(), t.y(), t.z(), rpy.x(), rpy.y(), rpy.z()});
    s.translation_m.push_back(t.norm());
    s.rotation_deg.push_back(rotation_angle_deg(E.topLeftCorner<3, 3>()));
  }
  for (size_t a = 0; a < 6; ++a) {
    std::vector<double> values;
    for (const auto& c : s.components) values.push_back(c[a]);
    const ErrorStats stats = compute_error_stats(values);
    s.axis[a] = AxisStats{stats.mean, stats.std};
  }
  s.t_rmse_m = compute_error_stats(s.translation_m).rmse;
  s.r_rmse_deg = compute_error_stats(s.rotation_deg).rmse;
  return s;
}

}  // namespace lvo::eval
