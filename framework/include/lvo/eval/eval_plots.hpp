#pragma once
// The pictures of an evaluation report (docs/METRICS.md "Pictures"), drawn with plots.hpp.
#include <string>
#include <vector>

#include "lvo/eval/evaluation.hpp"

namespace lvo::eval {

struct ReportImage {
  std::string file;     ///< name inside the report folder, e.g. "trajectory_top.png"
  std::string caption;  ///< one sentence for the HTML report
};

/// Writes trajectory_top.png, trajectory_side.png, pose_over_time.png, step_errors.png and
/// drift_per_length.png into `dir` (which must exist) and returns them in report order.
std::vector<ReportImage> write_evaluation_plots(const Evaluation& e, const std::string& dir);

struct LabeledTrajectory {
  std::string label;
  Poses T_world;  ///< already in the frame to draw (aligned to GT when there is one)
};

/// Top view (x-y) of every trajectory in one picture; `gt` (may be empty) drawn in black.
void write_trajectory_overlay(const std::string& path, const std::string& title, const Poses& gt,
                              const std::vector<LabeledTrajectory>& trajectories);

}  // namespace lvo::eval
