#pragma once
// One evaluation of an estimate against ground truth: association, alignment, every metric,
// and the run's speed when its diagnostics.csv is known. `lvo eval` and `lvo compare` share it.
#include <optional>
#include <string>
#include <vector>

#include "lvo/eval/alignment.hpp"
#include "lvo/eval/association.hpp"
#include "lvo/eval/diagnostics_summary.hpp"
#include "lvo/eval/metrics.hpp"
#include "lvo/eval/trajectory.hpp"

namespace lvo::eval {

struct EvalOptions {
  AssociationOptions association;
  AlignMode align = AlignMode::SE3;
  size_t n_to_align = 0;                                        ///< 0 = all poses
  std::vector<double> segment_lengths_m = handheld_segment_lengths_m();
  size_t drift_step_frames = 10;                                ///< the devkit's first-frame step
  RpeOptions rpe;
};

struct Evaluation {
  std::string title;          ///< names config and input, shown on every picture
  std::string gt_path, est_path;
  EvalOptions options;
  AssociatedPoses poses;      ///< T_world_est as read (not aligned)
  Alignment alignment;
  Poses T_world_est_aligned;  ///< the estimate in the GT world after `alignment`
  StepErrors step;            ///< on the aligned estimate (rigid alignment does not change it)
  Drift drift;
  Ape ape;
  Rpe rpe;
  std::optional<RunSpeed> speed;
};

/// Everything above from two trajectories. Throws InputError (association, too few poses) or
/// ConfigError (bad option values).
Evaluation evaluate(const Trajectory& gt, const Trajectory& est, const EvalOptions& options);

/// "<config stem> on <input file name>" from run_summary.json next to `est_path`, else the
/// estimate's path.
std::string describe_run(const std::string& est_path);

/// <folder of est_path>/diagnostics.csv when it exists.
std::optional<std::string> diagnostics_next_to(const std::string& est_path);

}  // namespace lvo::eval
