#pragma once
// runner.keyframe_anchoring: scan-to-scan steps, pulled towards registrations against a keyframe.
//
// Chaining scan-to-scan steps adds every step's error to the trajectory; matching against a
// keyframe (runner.keyframes) adds only one registration's error per keyframe, but each output
// step is then the difference of two registrations (about 1.4x the error). This keeps the
// scan-to-scan steps as the output and every few scans registers the current scan against the
// anchor (a keyframe scan); a fraction of the difference between the chained pose and that
// registration is then spread over the next steps. Per step the output is the scan-to-scan step
// plus a small, smooth correction; over distance the trajectory follows the keyframe chain.
// Pure pose bookkeeping (no plugins): the pipeline runs the registrations.
#include <optional>

#include <Eigen/Core>

namespace lvo {

struct KeyframeAnchorOptions {
  int every_scans = 4;           ///< register against the anchor every this many scans
  /// Fraction of the discrepancy removed per registration, rotation and translation apart: the
  /// chain's rotation error grows with every step while a registration over a metre holds the
  /// rotation well; its translation error is small against a registration's (centimetres over a
  /// metre of baseline), so translation is pulled more gently.
  double rotation_gain = 0.35;
  double translation_gain = 0.1;
  double max_translation_m = 1.0;  ///< a new anchor once the scan is this far from it ...
  double max_rotation_deg = 10.0;  ///< ... or has rotated this much
  double max_correction_m = 0.1;   ///< a registration further from the chain is not trusted ...
  double max_correction_deg = 1.0;  ///< ... nor one turned more than this
};

class KeyframeAnchor {
 public:
  explicit KeyframeAnchor(const KeyframeAnchorOptions& options = {}) : options_(options) {}

  bool has_anchor() const { return has_anchor_; }
  /// The scan just stepped becomes the anchor: at its registration against the old anchor when
  /// it has one (the anchors chain their registrations), else at its corrected pose.
  void set_anchor();
  /// Forget the anchor and any correction still pending (a failed step breaks the chain).
  void reset();

  /// The output step for this scan: the scan-to-scan step T_prev_cur with its share of the
  /// pending correction; also advances the pose of the scan in the anchor's frame.
  Eigen::Matrix4d correct_step(const Eigen::Matrix4d& T_prev_cur);
  /// Whether this scan is to be registered against the anchor: every every_scans scans, and
  /// always before it would become the next anchor (so that every anchor is registered).
  bool registration_due() const;
  /// The chained pose of the scan in the anchor's frame (the registration's seed).
  const Eigen::Matrix4d& T_anchor_cur() const { return T_anchor_cur_; }
  /// A registration of this scan against the anchor: sets the correction spread over the next
  /// every_scans steps. False (nothing changes) when it is implausibly far from the chain.
  bool add_registration(const Eigen::Matrix4d& T_anchor_cur_registered);
  /// The scan is far enough from the anchor to become the next one.
  bool wants_new_anchor() const;

 private:
  KeyframeAnchorOptions options_;
  bool has_anchor_ = false;
  Eigen::Matrix4d T_anchor_cur_ = Eigen::Matrix4d::Identity();
  int scans_since_registration_ = 0;
  Eigen::Matrix<double, 6, 1> pending_per_step_ = Eigen::Matrix<double, 6, 1>::Zero();  ///< (rotation vector, translation)
  int pending_steps_ = 0;
  std::optional<Eigen::Matrix4d> registered_now_;  ///< this scan's accepted registration, if any
};

}  // namespace lvo
