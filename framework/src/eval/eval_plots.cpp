#include "lvo/eval/eval_plots.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "lvo/eval/plots.hpp"

namespace lvo::eval {

namespace {

const cv::Scalar kEstimateColor = series_color(0);

std::vector<double> coordinate(const Poses& poses, int axis) {
  std::vector<double> out;
  out.reserve(poses.size());
  for (const Eigen::Matrix4d& T : poses) out.push_back(T(axis, 3));
  return out;
}

/// Removes the +-360 deg jumps of an angle sequence so the curve stays continuous.
std::vector<double> unwrap_deg(std::vector<double> a) {
  for (size_t i = 1; i < a.size(); ++i) a[i] -= 360.0 * std::round((a[i] - a[i - 1]) / 360.0);
  return a;
}

std::vector<double> angle(const Poses& poses, int rpy_index) {
  std::vector<double> out;
  out.reserve(poses.size());
  for (const Eigen::Matrix4d& T : poses) out.push_back(roll_pitch_yaw_deg(T.topLeftCorner<3, 3>())(rpy_index));
  return unwrap_deg(out);
}

/// The estimate's unwrapped angles moved by whole turns so they start on the GT's branch.
std::vector<double> same_branch(std::vector<double> est_deg, const std::vector<double>& gt_deg) {
  if (est_deg.empty() || gt_deg.empty()) return est_deg;
  const double turns = std::round((est_deg.front() - gt_deg.front()) / 360.0);
  for (double& a : est_deg) a -= 360.0 * turns;
  return est_deg;
}

std::vector<double> relative_times(const std::vector<double>& t, double t0) {
  std::vector<double> out = t;
  for (double& v : out) v -= t0;
  return out;
}

std::string time_label(const Evaluation& e) {
  return e.poses.mode == AssociationMode::Index ? "pose index [-]" : "time since the first pose [s]";
}

std::string estimate_name(const Evaluation& e) {
  return std::string("estimate (") + align_mode_name(e.alignment.mode) + "-aligned)";
}

PlotSeries series(const std::string& name, std::vector<double> x, std::vector<double> y, cv::Scalar color,
                  SeriesStyle style = SeriesStyle::Line) {
  PlotSeries s;
  s.name = name;
  s.x = std::move(x);
  s.y = std::move(y);
  s.color = color;
  s.style = style;
  return s;
}

/// One projection of GT and estimate: axes a (horizontal) and b (vertical) of the world frame.
PlotPanel view_panel(const Evaluation& e, int a, int b, bool equal_aspect, const std::string& title) {
  static const char* names[] = {"x", "y", "z"};
  PlotPanel p;
  p.title = title;
  p.x_label = std::string(names[a]) + " [m]";
  p.y_label = std::string(names[b]) + " [m]";
  p.equal_aspect = equal_aspect;
  p.series.push_back(series("ground truth", coordinate(e.poses.T_world_gt, a), coordinate(e.poses.T_world_gt, b), kGroundTruthColor));
  p.series.push_back(series(estimate_name(e), coordinate(e.T_world_est_aligned, a), coordinate(e.T_world_est_aligned, b), kEstimateColor));
  p.series.push_back(series("start", {e.poses.T_world_gt.front()(a, 3)}, {e.poses.T_world_gt.front()(b, 3)}, series_color(2),
                            SeriesStyle::Markers));
  return p;
}

PlotFigure figure(const std::string& title, int rows, int cols, int width_px = 1200, int height_px = 800) {
  PlotFigure f;
  f.title = title;
  f.rows = rows;
  f.cols = cols;
  f.width_px = width_px;
  f.height_px = height_px;
  return f;
}

PlotFigure pose_over_time_figure(const Evaluation& e) {
  PlotFigure f = figure(e.title + ": pose over time (GT world frame)", 3, 2, 1400, 1000);
  const std::vector<double> t = relative_times(e.poses.time_s, e.poses.time_s.front());
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 2; ++col) {
      const int axis = row;  // left column x, y, z; right column roll, pitch, yaw
      PlotPanel p;
      p.x_label = time_label(e);
      const bool position = col == 0;
      const size_t k = static_cast<size_t>(position ? axis : 3 + axis);
      p.title = std::string(kAxisNames[k]);
      p.y_label = std::string(kAxisNames[k]) + " [" + kAxisUnits[k] + "]";
      const auto gt = position ? coordinate(e.poses.T_world_gt, axis) : angle(e.poses.T_world_gt, axis);
      const auto est = position ? coordinate(e.T_world_est_aligned, axis) : same_branch(angle(e.T_world_est_aligned, axis), gt);
      p.series.push_back(series("ground truth", t, gt, kGroundTruthColor));
      p.series.push_back(series(estimate_name(e), t, est, kEstimateColor));
      f.panels.push_back(std::move(p));
    }
  return f;
}

PlotFigure step_error_figure(const Evaluation& e) {
  PlotFigure f = figure(e.title + ": per-step error E_i = (Q_i^-1 Q_i+1)^-1 (P_i^-1 P_i+1)", 2, 2, 1400, 900);
  const std::vector<double> t = relative_times(e.step.time_s, e.poses.time_s.front());
  for (int group = 0; group < 2; ++group) {
    PlotPanel components;
    components.title = group == 0 ? "translation error per axis" : "rotation error per axis";
    components.x_label = time_label(e);
    components.y_label = group == 0 ? "error [m]" : "error [deg]";
    for (size_t a = 0; a < 3; ++a) {
      const size_t k = static_cast<size_t>(group * 3) + a;
      std::vector<double> v;
      for (const auto& c : e.step.components) v.push_back(c[k]);
      components.series.push_back(series(kAxisNames[k], t, v, series_color(a)));
    }
    PlotPanel norm;
    norm.x_label = time_label(e);
    char rmse[96];
    if (group == 0) {
      std::snprintf(rmse, sizeof(rmse), "|t(E_i)|  (RMSE %.4f m)", e.step.t_rmse_m);
      norm.y_label = "translation error [m]";
      norm.series.push_back(series("|t(E_i)|", t, e.step.translation_m, kEstimateColor));
    } else {
      std::snprintf(rmse, sizeof(rmse), "angle(E_i)  (RMSE %.4f deg)", e.step.r_rmse_deg);
      norm.y_label = "rotation error [deg]";
      norm.series.push_back(series("angle(E_i)", t, e.step.rotation_deg, kEstimateColor));
    }
    norm.title = rmse;
    f.panels.push_back(std::move(components));
    f.panels.push_back(std::move(norm));
  }
  return f;
}

PlotFigure drift_figure(const Evaluation& e) {
  PlotFigure f = figure(e.title + ": relative drift per segment length (KITTI devkit procedure)", 1, 2, 1400, 650);
  const Drift& d = e.drift;
  for (int group = 0; group < 2; ++group) {
    PlotPanel p;
    p.x_label = "segment length [m]";
    p.y_label = group == 0 ? "translational error [%]" : "rotational error [deg/m]";
    p.title = group == 0 ? "translation" : "rotation";
    std::vector<double> L, v;
    for (const DriftLength& dl : d.per_length) {
      L.push_back(dl.length_m);
      v.push_back(group == 0 ? dl.t_pct : dl.r_deg_per_m);
    }
    p.series.push_back(series("mean per length", L, v, kEstimateColor, SeriesStyle::LineMarkers));
    if (d.count > 0 && !L.empty()) {
      const double mean = group == 0 ? d.t_pct : d.r_deg_per_m;
      p.series.push_back(series("mean over all segments", {L.front(), L.back()}, {mean, mean}, series_color(1)));
    } else {
      char note[160];
      std::snprintf(note, sizeof(note), "no segment: the GT path (%.1f m) is shorter than every segment length",
                    d.gt_path_length_m);
      p.note = note;
    }
    f.panels.push_back(std::move(p));
  }
  return f;
}

}  // namespace

std::vector<ReportImage> write_evaluation_plots(const Evaluation& e, const std::string& dir) {
  const auto path = [&](const std::string& name) { return (std::filesystem::path(dir) / name).string(); };
  std::vector<ReportImage> images;
  PlotFigure top = figure(e.title + ": trajectory, top view", 1, 1, 1100, 1000);
  top.panels.push_back(view_panel(e, 0, 1, true, "x-y (to scale)"));
  write_png(render_figure(top), path("trajectory_top.png"));
  images.push_back({"trajectory_top.png", "Top view (x-y, to scale) of the ground truth and the aligned estimate."});

  PlotFigure side = figure(e.title + ": trajectory, side view", 1, 1, 1200, 700);
  side.panels.push_back(view_panel(e, 0, 2, false, "x-z (z exaggerated: axes not to scale)"));
  write_png(render_figure(side), path("trajectory_side.png"));
  images.push_back({"trajectory_side.png", "Side view (x-z); the vertical axis is stretched to show height errors."});

  write_png(render_figure(pose_over_time_figure(e)), path("pose_over_time.png"));
  images.push_back({"pose_over_time.png", "Position and roll/pitch/yaw over time, ground truth vs. aligned estimate."});
  write_png(render_figure(step_error_figure(e)), path("step_errors.png"));
  images.push_back({"step_errors.png", "Per-step errors over time: signed per-axis components and magnitudes."});
  write_png(render_figure(drift_figure(e)), path("drift_per_length.png"));
  images.push_back({"drift_per_length.png", "Relative drift per segment length (translation in %, rotation in deg/m)."});
  return images;
}

void write_trajectory_overlay(const std::string& path, const std::string& title, const Poses& gt,
                              const std::vector<LabeledTrajectory>& trajectories) {
  PlotFigure f = figure(title, 1, 1, 1200, 1000);
  PlotPanel p;
  p.title = gt.empty() ? "x-y (to scale), each in its first scan's frame" : "x-y (to scale), estimates aligned to GT";
  p.x_label = "x [m]";
  p.y_label = "y [m]";
  p.equal_aspect = true;
  if (!gt.empty()) p.series.push_back(series("ground truth", coordinate(gt, 0), coordinate(gt, 1), kGroundTruthColor));
  for (size_t k = 0; k < trajectories.size(); ++k)
    p.series.push_back(series(trajectories[k].label, coordinate(trajectories[k].T_world, 0),
                              coordinate(trajectories[k].T_world, 1), series_color(k)));
  if (trajectories.empty()) p.note = "no trajectory";
  f.panels.push_back(std::move(p));
  write_png(render_figure(f), path);
}

}  // namespace lvo::eval
