#include "lvo/eval/evaluation.hpp"

#include <filesystem>

namespace fs = std::filesystem;

namespace lvo::eval {

Evaluation evaluate(const Trajectory& gt, const Trajectory& est, const EvalOptions& options) {
  Evaluation e;
  e.gt_path = gt.path;
  e.est_path = est.path;
  e.options = options;
  e.poses = associate(gt, est, options.association);
  e.alignment = align_trajectory(e.poses.T_world_gt, e.poses.T_world_est, options.align, options.n_to_align);
  e.T_world_est_aligned = apply_alignment(e.alignment, e.poses.T_world_est);
  // Relative metrics on the aligned estimate, as evo does: a rigid alignment leaves them unchanged,
  // a Sim(3) one corrects the scale of every relative translation.
  e.step = compute_step_errors(e.poses.T_world_gt, e.T_world_est_aligned, e.poses.time_s);
  e.drift = compute_drift(e.poses.T_world_gt, e.T_world_est_aligned, options.segment_lengths_m, options.drift_step_frames);
  e.ape = compute_ape(e.poses.T_world_gt, e.T_world_est_aligned);
  e.rpe = compute_rpe(e.poses.T_world_gt, e.T_world_est_aligned, options.rpe);
  e.title = describe_run(est.path);
  return e;
}

std::string describe_run(const std::string& est_path) {
  const fs::path dir = fs::path(est_path).parent_path();
  try {
    if (const auto info = read_run_summary((dir / "run_summary.json").string()))
      return fs::path(info->config).stem().string() + " on " + fs::path(info->input).filename().string();
  } catch (const std::exception&) {
    // A foreign run_summary.json only costs the nicer title.
  }
  return est_path;
}

std::optional<std::string> diagnostics_next_to(const std::string& est_path) {
  const fs::path p = fs::path(est_path).parent_path() / "diagnostics.csv";
  if (fs::exists(p)) return p.string();
  return std::nullopt;
}

}  // namespace lvo::eval
