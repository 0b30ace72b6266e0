// Statistics and rotation helpers shared by every metric.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "lvo/eval/metrics.hpp"

namespace lvo::eval {

namespace {
constexpr double kRadToDeg = 180.0 / M_PI;
}

ErrorStats compute_error_stats(const std::vector<double>& values) {
  ErrorStats s;
  s.count = values.size();
  if (values.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.rmse = s.mean = s.median = s.std = s.min = s.max = nan;
    return s;
  }
  const double n = static_cast<double>(values.size());
  double sum = 0, sum_sq = 0;
  for (double v : values) {
    sum += v;
    sum_sq += v * v;
  }
  s.mean = sum / n;
  s.rmse = std::sqrt(sum_sq / n);
  double var = 0;
  for (double v : values) var += (v - s.mean) * (v - s.mean);  // two-pass: no cancellation
  s.std = std::sqrt(var / n);
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  const size_t mid = sorted.size() / 2;
  s.median = sorted.size() % 2 ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]);
  s.min = sorted.front();
  s.max = sorted.back();
  return s;
}

Eigen::Vector3d roll_pitch_yaw_deg(const Eigen::Matrix3d& R) {
  // R = Rz(yaw) Ry(pitch) Rx(roll): R(2,0) = -sin(pitch), R(2,1)/R(2,2) = tan(roll), R(1,0)/R(0,0) = tan(yaw).
  const double sin_pitch = std::clamp(-R(2, 0), -1.0, 1.0);
  const double pitch = std::asin(sin_pitch);
  double roll = 0, yaw = 0;
  if (std::abs(sin_pitch) < 1.0 - 1e-12) {
    roll = std::atan2(R(2, 1), R(2, 2));
    yaw = std::atan2(R(1, 0), R(0, 0));
  } else {
    // Gimbal lock: only roll -/+ yaw is defined; put it all in yaw.
    yaw = std::atan2(-R(0, 1), R(1, 1));
  }
  return Eigen::Vector3d(roll, pitch, yaw) * kRadToDeg;
}

double rotation_angle_deg(const Eigen::Matrix3d& R) {
  const double c = std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * kRadToDeg;
}

Eigen::Matrix4d relative_pose(const Eigen::Matrix4d& A, const Eigen::Matrix4d& B) {
  Eigen::Matrix4d A_inv = Eigen::Matrix4d::Identity();
  const Eigen::Matrix3d Rt = A.topLeftCorner<3, 3>().transpose();
  A_inv.topLeftCorner<3, 3>() = Rt;
  A_inv.topRightCorner<3, 1>() = -Rt * A.topRightCorner<3, 1>();
  return A_inv * B;
}

}  // namespace lvo::eval
