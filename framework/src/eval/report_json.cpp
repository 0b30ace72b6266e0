// metrics.json: the flat keys (same as metrics.csv) plus the detail a script may want.
#include "eval/json_writer.hpp"
#include "lvo/eval/report.hpp"

namespace lvo::eval {

namespace {

void stats_object(JsonWriter& j, const std::string& key, const ErrorStats& s) {
  j.begin_object(key);
  j.integer("count", static_cast<long long>(s.count));
  j.number("rmse", s.rmse);
  j.number("mean", s.mean);
  j.number("median", s.median);
  j.number("std", s.std);
  j.number("min", s.min);
  j.number("max", s.max);
  j.end_object();
}

void association_object(JsonWriter& j, const Evaluation& e) {
  j.begin_object("association");
  j.string("mode", e.poses.mode == AssociationMode::Index ? "index" : "timestamp");
  j.number("t_max_diff_s", e.options.association.max_time_diff_s);
  j.number("t_offset_s", e.options.association.time_offset_s);
  j.integer("gt_poses", static_cast<long long>(e.poses.gt_total));
  j.integer("est_poses", static_cast<long long>(e.poses.est_total));
  j.integer("pairs", static_cast<long long>(e.poses.size()));
  j.number("max_abs_time_diff_s", e.poses.max_abs_time_diff_s);
  j.boolean("gt_interpolated", e.poses.gt_interpolated);
  j.end_object();
}

void alignment_object(JsonWriter& j, const Alignment& a) {
  j.begin_object("alignment");
  j.string("mode", align_mode_name(a.mode));
  j.integer("num_poses_used", static_cast<long long>(a.num_poses_used));
  j.number("scale", a.scale);
  j.boolean("degenerate_positions", a.degenerate_positions);
  j.begin_array("R_gt_est");
  for (int r = 0; r < 3; ++r) {
    j.begin_array();
    for (int c = 0; c < 3; ++c) j.number("", a.R_gt_est(r, c));
    j.end_array();
  }
  j.end_array();
  j.begin_array("t_gt_est_m");
  for (int r = 0; r < 3; ++r) j.number("", a.t_gt_est_m(r));
  j.end_array();
  j.end_object();
}

void step_object(JsonWriter& j, const StepErrors& s) {
  j.begin_object("step");
  j.integer("count", static_cast<long long>(s.count()));
  j.number("t_rmse_m", s.t_rmse_m);
  j.number("r_rmse_deg", s.r_rmse_deg);
  j.begin_object("axes");
  for (size_t a = 0; a < 6; ++a) {
    j.begin_object(kAxisNames[a]);
    j.string("unit", kAxisUnits[a]);
    j.number("mean", s.axis[a].mean);
    j.number("std", s.axis[a].std);
    j.end_object();
  }
  j.end_object();
  stats_object(j, "translation_m", compute_error_stats(s.translation_m));
  stats_object(j, "rotation_deg", compute_error_stats(s.rotation_deg));
  j.end_object();
}

void drift_object(JsonWriter& j, const Drift& d) {
  j.begin_object("drift");
  j.integer("step_frames", static_cast<long long>(d.step_frames));
  j.number("gt_path_length_m", d.gt_path_length_m);
  j.integer("count", static_cast<long long>(d.count));
  j.number("t_pct", d.t_pct);
  j.number("r_deg_per_m", d.r_deg_per_m);
  j.begin_array("segments");
  for (const DriftLength& l : d.per_length) {
    j.begin_object();
    j.number("length_m", l.length_m);
    j.integer("count", static_cast<long long>(l.count));
    j.number("t_pct", l.t_pct);
    j.number("r_deg_per_m", l.r_deg_per_m);
    j.end_object();
  }
  j.end_array();
  j.end_object();
}

void rpe_object(JsonWriter& j, const Rpe& r) {
  j.begin_object("rpe");
  j.number("delta", r.options.delta);
  j.string("delta_unit", r.options.unit == DeltaUnit::Frames ? "f" : "m");
  j.boolean("all_pairs", r.options.all_pairs);
  j.integer("pairs", static_cast<long long>(r.pairs.size()));
  stats_object(j, "translation_m", r.t);
  stats_object(j, "rotation_deg", r.r);
  j.end_object();
}

void speed_object(JsonWriter& j, const std::optional<RunSpeed>& speed) {
  if (!speed) {
    j.null("speed");
    return;
  }
  j.begin_object("speed");
  j.string("diagnostics", speed->path);
  j.integer("scans", static_cast<long long>(speed->scans));
  j.integer("steps_ok", static_cast<long long>(speed->steps_ok));
  j.integer("fallbacks", static_cast<long long>(speed->fallbacks));
  j.number("fps", speed->fps);
  j.number("ms_per_scan", speed->ms_per_scan);
  j.begin_object("mean_stage_ms");
  for (size_t k = 0; k < kStageColumns.size(); ++k) j.number(kStageColumns[k], speed->mean_stage_ms[k]);
  j.end_object();
  j.number("matches_per_scan", speed->matches_per_scan);
  j.number("lifted_per_scan", speed->lifted_per_scan);
  j.number("inliers_per_scan", speed->inliers_per_scan);
  j.number("inlier_ratio", speed->inlier_ratio);
  j.end_object();
}

}  // namespace

std::string metrics_json(const Evaluation& e) {
  JsonWriter j;
  j.begin_object();
  j.string("title", e.title);
  j.string("gt", e.gt_path);
  j.string("est", e.est_path);
  for (const MetricEntry& m : flat_metrics(e)) j.number(m.key, m.value);
  association_object(j, e);
  alignment_object(j, e.alignment);
  step_object(j, e.step);
  drift_object(j, e.drift);
  stats_object(j, "ate", e.ape.t);
  stats_object(j, "ape_rotation_deg", e.ape.r);
  rpe_object(j, e.rpe);
  speed_object(j, e.speed);
  j.end_object();
  return j.text();
}

}  // namespace lvo::eval
