// The flat metric list and the human table (both read from the same entries, so the table,
// metrics.json and metrics.csv cannot disagree).
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "lvo/errors.hpp"
#include "eval/json_writer.hpp"
#include "lvo/eval/report.hpp"

namespace lvo::eval {

namespace {

std::string length_key(double length_m) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", length_m);
  return buf;
}

void add_stats(std::vector<MetricEntry>& out, const std::string& prefix, const ErrorStats& s, const std::string& unit,
               const std::string& unit_suffix) {
  out.push_back({prefix + "rmse_" + unit_suffix, s.rmse, unit});
  out.push_back({prefix + "mean_" + unit_suffix, s.mean, unit});
  out.push_back({prefix + "median_" + unit_suffix, s.median, unit});
  out.push_back({prefix + "std_" + unit_suffix, s.std, unit});
  out.push_back({prefix + "min_" + unit_suffix, s.min, unit});
  out.push_back({prefix + "max_" + unit_suffix, s.max, unit});
}

std::string cell(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

}  // namespace

std::vector<MetricEntry> flat_metrics(const Evaluation& e) {
  std::vector<MetricEntry> m;
  m.push_back({"num_poses", static_cast<double>(e.poses.size()), ""});
  m.push_back({"gt_poses", static_cast<double>(e.poses.gt_total), ""});
  m.push_back({"est_poses", static_cast<double>(e.poses.est_total), ""});
  m.push_back({"max_time_diff_s", e.poses.max_abs_time_diff_s, "s"});
  m.push_back({"gt_path_length_m", e.drift.gt_path_length_m, "m"});
  m.push_back({"alignment_scale", e.alignment.scale, ""});
  add_stats(m, "ate_", e.ape.t, "m", "m");  // ate_rmse_m first
  m.push_back({"ape_r_rmse_deg", e.ape.r.rmse, "deg"});
  m.push_back({"step_count", static_cast<double>(e.step.count()), ""});
  m.push_back({"step_t_rmse_m", e.step.t_rmse_m, "m"});
  m.push_back({"step_r_rmse_deg", e.step.r_rmse_deg, "deg"});
  for (size_t a = 0; a < 6; ++a) {
    const std::string base = std::string("step_") + kAxisNames[a] + "_";
    m.push_back({base + "mean_" + kAxisUnits[a], e.step.axis[a].mean, kAxisUnits[a]});
    m.push_back({base + "std_" + kAxisUnits[a], e.step.axis[a].std, kAxisUnits[a]});
  }
  m.push_back({"drift_t_pct", e.drift.t_pct, "%"});
  m.push_back({"drift_r_deg_per_m", e.drift.r_deg_per_m, "deg/m"});
  m.push_back({"drift_segments", static_cast<double>(e.drift.count), ""});
  for (const DriftLength& d : e.drift.per_length) {
    const std::string base = "drift_" + length_key(d.length_m) + "m_";
    m.push_back({base + "t_pct", d.t_pct, "%"});
    m.push_back({base + "r_deg_per_m", d.r_deg_per_m, "deg/m"});
    m.push_back({base + "count", static_cast<double>(d.count), ""});
  }
  m.push_back({"rpe_pairs", static_cast<double>(e.rpe.pairs.size()), ""});
  add_stats(m, "rpe_t_", e.rpe.t, "m", "m");
  add_stats(m, "rpe_r_", e.rpe.r, "deg", "deg");
  if (e.speed) {
    const RunSpeed& s = *e.speed;
    m.push_back({"scans", static_cast<double>(s.scans), ""});
    m.push_back({"steps_ok", static_cast<double>(s.steps_ok), ""});
    m.push_back({"fallbacks", static_cast<double>(s.fallbacks), ""});
    m.push_back({"fps", s.fps, "1/s"});
    m.push_back({"ms_per_scan", s.ms_per_scan, "ms"});
    for (size_t k = 0; k < kStageColumns.size(); ++k) m.push_back({kStageColumns[k], s.mean_stage_ms[k], "ms"});
    m.push_back({"matches_per_scan", s.matches_per_scan, ""});
    m.push_back({"lifted_per_scan", s.lifted_per_scan, ""});
    m.push_back({"inliers_per_scan", s.inliers_per_scan, ""});
    m.push_back({"inlier_ratio", s.inlier_ratio, ""});
  }
  return m;
}

std::string format_summary_table(const Evaluation& e) {
  std::string out;
  char line[256];
  const auto row = [&](const char* fmt, auto... args) {
    std::snprintf(line, sizeof(line), fmt, args...);
    out += line;
  };
  row("%s\n", e.title.c_str());
  row("  %zu poses associated (%s; GT %zu, estimate %zu), alignment %s, GT path %.2f m\n", e.poses.size(),
      e.poses.mode == AssociationMode::Index ? "by index"
      : e.poses.gt_interpolated             ? "by timestamp, GT interpolated"
                                            : "by timestamp",
      e.poses.gt_total, e.poses.est_total,
      align_mode_name(e.alignment.mode), e.drift.gt_path_length_m);
  if (e.alignment.degenerate_positions)
    out += "  (positions nearly collinear: alignment rotation taken from the orientations, see docs/METRICS.md)\n";
  row("\nper-step error, %zu steps\n  %-16s %14s %14s\n", e.step.count(), "component", "mean", "std");
  for (size_t a = 0; a < 6; ++a) {
    const std::string name = std::string(kAxisNames[a]) + " [" + kAxisUnits[a] + "]";
    row("  %-16s %14s %14s\n", name.c_str(), cell(e.step.axis[a].mean, 6).c_str(), cell(e.step.axis[a].std, 6).c_str());
  }
  row("  RMSE: translation %s m, rotation %s deg\n", cell(e.step.t_rmse_m, 6).c_str(), cell(e.step.r_rmse_deg, 6).c_str());
  row("\nrelative drift, a segment every %zu frames\n  %-16s %14s %14s %10s\n", e.drift.step_frames, "length",
      "t_rel [%]", "r_rel [deg/m]", "segments");
  for (const DriftLength& d : e.drift.per_length) {
    char length[32];
    std::snprintf(length, sizeof(length), "%g m", d.length_m);
    row("  %-16s %14s %14s %10zu\n", length, cell(d.t_pct, 3).c_str(), cell(d.r_deg_per_m, 5).c_str(), d.count);
  }
  row("  %-16s %14s %14s %10zu\n", "all (pooled)", cell(e.drift.t_pct, 3).c_str(), cell(e.drift.r_deg_per_m, 5).c_str(),
      e.drift.count);
  row("\nATE (%s-aligned): rmse %s m, mean %s m, median %s m, max %s m\n", align_mode_name(e.alignment.mode),
      cell(e.ape.t.rmse, 4).c_str(), cell(e.ape.t.mean, 4).c_str(), cell(e.ape.t.median, 4).c_str(),
      cell(e.ape.t.max, 4).c_str());
  row("RPE (delta %g %s, %zu pairs): translation rmse %s m, rotation rmse %s deg\n", e.rpe.options.delta,
      e.rpe.options.unit == DeltaUnit::Frames ? "frame(s)" : "m", e.rpe.pairs.size(), cell(e.rpe.t.rmse, 4).c_str(),
      cell(e.rpe.r.rmse, 4).c_str());
  if (e.speed) {
    const RunSpeed& s = *e.speed;
    row("\nspeed: %.1f scans/s, %.2f ms/scan (", s.fps, s.ms_per_scan);
    for (size_t k = 0; k + 1 < kStageColumns.size(); ++k)
      row("%s%s %.2f", k ? ", " : "", std::string(kStageColumns[k]).substr(0, std::strlen(kStageColumns[k]) - 3).c_str(),
          s.mean_stage_ms[k]);
    row(")\nmatching: %.1f matches/scan, %.1f inliers/scan, inlier ratio %.3f; %zu scans, %zu fallbacks\n",
        s.matches_per_scan, s.inliers_per_scan, s.inlier_ratio, s.scans, s.fallbacks);
  }
  return out;
}

std::string metrics_csv(const Evaluation& e) {
  std::string out = "metric,value,unit\n";
  for (const MetricEntry& m : flat_metrics(e)) {
    const std::string v = std::isfinite(m.value) ? JsonWriter::format_number(m.value) : "";
    out += m.key + "," + v + "," + m.unit + "\n";
  }
  return out;
}

void write_text_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path + ": cannot create file: " + std::strerror(errno));
  out << text;
  if (!out.flush()) throw InputError(path + ": write failed");
}

void write_evaluation_report(const Evaluation& e, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create report folder: " + ec.message());
  const auto path = [&](const char* name) { return (std::filesystem::path(dir) / name).string(); };
  write_text_file(path("metrics.json"), metrics_json(e));
  write_text_file(path("metrics.csv"), metrics_csv(e));
  const std::vector<ReportImage> images = write_evaluation_plots(e, dir);
  write_text_file(path("report.html"), report_html(e, dir, images));
}

}  // namespace lvo::eval
