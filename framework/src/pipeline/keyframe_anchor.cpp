#include "lvo/pipeline/keyframe_anchor.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "pipeline/rotation_vector.hpp"

namespace lvo {

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

/// The motion of a (rotation vector, translation) pair, rotation and translation separately.
Eigen::Matrix4d motion_of(const Eigen::Matrix<double, 6, 1>& x) {
  Eigen::Matrix4d C = Eigen::Matrix4d::Identity();
  C.topLeftCorner<3, 3>() = rotation_of(x.head<3>());
  C.topRightCorner<3, 1>() = x.tail<3>();
  return C;
}

}  // namespace

void KeyframeAnchor::set_anchor() {
  // The new anchor's pose continues the chain of anchors: where this scan was registered against
  // the old one (so the anchors form a keyframe chain of their own, and what the output chain
  // still differs from it is corrected against the new anchor). Without a registration, where
  // the output will be once the pending correction is applied: the steps that apply it then move
  // the chain towards the anchor, not away from it.
  if (has_anchor_ && registered_now_)
    T_anchor_cur_ = registered_now_->inverse() * T_anchor_cur_;
  else
    T_anchor_cur_ = motion_of(pending_per_step_ * pending_steps_).inverse();
  has_anchor_ = true;
  registered_now_.reset();
  scans_since_registration_ = 0;
}

void KeyframeAnchor::reset() {
  has_anchor_ = false;
  registered_now_.reset();
  T_anchor_cur_.setIdentity();
  scans_since_registration_ = 0;
  pending_per_step_.setZero();
  pending_steps_ = 0;
}

Eigen::Matrix4d KeyframeAnchor::correct_step(const Eigen::Matrix4d& T_prev_cur) {
  Eigen::Matrix4d step = T_prev_cur;
  if (pending_steps_ > 0) {  // in the current scan's frame
    step = step * motion_of(pending_per_step_);
    --pending_steps_;
  }
  T_anchor_cur_ = T_anchor_cur_ * step;
  ++scans_since_registration_;
  registered_now_.reset();
  return step;
}

bool KeyframeAnchor::registration_due() const {
  return has_anchor_ && (scans_since_registration_ >= std::max(1, options_.every_scans) || wants_new_anchor());
}

bool KeyframeAnchor::wants_new_anchor() const {
  if (!has_anchor_) return true;
  const Eigen::Matrix3d R = T_anchor_cur_.topLeftCorner<3, 3>();
  return T_anchor_cur_.topRightCorner<3, 1>().norm() > options_.max_translation_m ||
         rotation_vector_of(R).norm() * kRadToDeg > options_.max_rotation_deg;
}

bool KeyframeAnchor::add_registration(const Eigen::Matrix4d& T_anchor_cur_registered) {
  scans_since_registration_ = 0;
  if (!T_anchor_cur_registered.allFinite()) return false;
  // The discrepancy in the current scan's frame, from where the chain will be once the
  // correction still pending is applied: intended * D = registered.
  const Eigen::Matrix<double, 6, 1> remaining = pending_per_step_ * pending_steps_;
  const Eigen::Matrix4d D = (T_anchor_cur_ * motion_of(remaining)).inverse() * T_anchor_cur_registered;
  Eigen::Matrix<double, 6, 1> d;
  d << rotation_vector_of(D.topLeftCorner<3, 3>()), D.topRightCorner<3, 1>();
  if (d.tail<3>().norm() > options_.max_correction_m || d.head<3>().norm() * kRadToDeg > options_.max_correction_deg)
    return false;
  const int steps = std::max(1, options_.every_scans);
  Eigen::Matrix<double, 6, 1> gained;
  gained << options_.rotation_gain * d.head<3>(), options_.translation_gain * d.tail<3>();
  pending_per_step_ = (remaining + gained) / steps;  // first order: all of it is small
  pending_steps_ = steps;
  registered_now_ = T_anchor_cur_registered;
  return true;
}

}  // namespace lvo
