// report.html: one self-contained page (PNGs embedded as data URIs, so it can be mailed or
// archived alone) that also links each PNG file by name.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lvo/errors.hpp"
#include "lvo/eval/report.hpp"

namespace lvo::eval {

namespace {

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += {table[(v >> 18) & 63], table[(v >> 12) & 63], table[(v >> 6) & 63], table[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += {table[(v >> 18) & 63], table[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += {table[(v >> 18) & 63], table[(v >> 12) & 63], table[(v >> 6) & 63], '='};
  }
  return out;
}

std::string read_binary(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read picture for the HTML report");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

std::string num(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

std::string tr(std::initializer_list<std::string> cells, const char* tag = "td") {
  std::string row = "<tr>";
  for (const std::string& c : cells) row += std::string("<") + tag + ">" + c + "</" + tag + ">";
  return row + "</tr>\n";
}

std::string step_table(const StepErrors& s) {
  std::string t = "<table>\n" + tr({"component", "mean", "std"}, "th");
  for (size_t a = 0; a < 6; ++a)
    t += tr({std::string(kAxisNames[a]) + " [" + kAxisUnits[a] + "]", num(s.axis[a].mean, 6), num(s.axis[a].std, 6)});
  t += tr({"RMSE translation [m]", num(s.t_rmse_m, 6), ""});
  t += tr({"RMSE rotation [deg]", num(s.r_rmse_deg, 6), ""});
  return t + "</table>\n";
}

std::string drift_table(const Drift& d) {
  std::string t = "<table>\n" + tr({"segment length [m]", "segments", "t_rel [%]", "r_rel [deg/m]"}, "th");
  for (const DriftLength& l : d.per_length)
    t += tr({num(l.length_m, 0), std::to_string(l.count), num(l.t_pct, 3), num(l.r_deg_per_m, 5)});
  t += tr({"<b>all (pooled)</b>", std::to_string(d.count), "<b>" + num(d.t_pct, 3) + "</b>", "<b>" + num(d.r_deg_per_m, 5) + "</b>"});
  return t + "</table>\n";
}

std::string stats_row(const std::string& name, const ErrorStats& s, int decimals) {
  return tr({name, std::to_string(s.count), num(s.rmse, decimals), num(s.mean, decimals), num(s.median, decimals),
             num(s.std, decimals), num(s.min, decimals), num(s.max, decimals)});
}

std::string pose_error_table(const Evaluation& e) {
  std::string t = "<table>\n" + tr({"error", "n", "rmse", "mean", "median", "std", "min", "max"}, "th");
  t += stats_row("ATE: APE translation [m]", e.ape.t, 4);
  t += stats_row("APE rotation [deg]", e.ape.r, 4);
  char rpe[96];
  std::snprintf(rpe, sizeof(rpe), "RPE (delta %g %s) ", e.rpe.options.delta, e.rpe.options.unit == DeltaUnit::Frames ? "frames" : "m");
  t += stats_row(std::string(rpe) + "translation [m]", e.rpe.t, 4);
  t += stats_row(std::string(rpe) + "rotation [deg]", e.rpe.r, 4);
  return t + "</table>\n";
}

std::string speed_table(const RunSpeed& s) {
  std::string t = "<table>\n" + tr({"quantity", "value"}, "th");
  t += tr({"scans (ok / fallback)", std::to_string(s.scans) + " (" + std::to_string(s.steps_ok) + " / " + std::to_string(s.fallbacks) + ")"});
  t += tr({"scans per second (pipeline)", num(s.fps, 1)});
  for (size_t k = 0; k < kStageColumns.size(); ++k) t += tr({std::string(kStageColumns[k]) + " (mean)", num(s.mean_stage_ms[k], 3)});
  t += tr({"matches per scan", num(s.matches_per_scan, 1)});
  t += tr({"lifted per scan", num(s.lifted_per_scan, 1)});
  t += tr({"inliers per scan", num(s.inliers_per_scan, 1)});
  t += tr({"inlier ratio (TP rate)", num(s.inlier_ratio, 3)});
  return t + "</table>\n";
}

}  // namespace

std::string report_html(const Evaluation& e, const std::string& dir, const std::vector<ReportImage>& images) {
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" + escape(e.title) +
                  " - lidarvo evaluation</title>\n<style>body{font-family:sans-serif;max-width:1450px;margin:2em auto;"
                  "padding:0 1em;color:#222}table{border-collapse:collapse;margin:0.5em 0 1.5em}td,th{border:1px solid "
                  "#bbb;padding:3px 10px;text-align:right}th{background:#eee}td:first-child{text-align:left}"
                  "img{max-width:100%;border:1px solid #ddd}figure{margin:1em 0 2em}code{background:#f4f4f4}</style>"
                  "</head><body>\n";
  h += "<h1>" + escape(e.title) + "</h1>\n<p>Ground truth <code>" + escape(e.gt_path) + "</code>, estimate <code>" +
       escape(e.est_path) + "</code>.<br>" + std::to_string(e.poses.size()) + " poses associated " +
       (e.poses.mode == AssociationMode::Index
            ? "by index"
            : std::string(e.poses.gt_interpolated ? "by timestamp, GT interpolated (largest |dt| to the nearer GT pose "
                                                  : "by timestamp (largest |dt| ") +
                  num(e.poses.max_abs_time_diff_s, 4) + " s)") +
       " of " + std::to_string(e.poses.gt_total) + " GT and " + std::to_string(e.poses.est_total) +
       " estimated; alignment <b>" + align_mode_name(e.alignment.mode) + "</b> (scale " + num(e.alignment.scale, 5) +
       (e.alignment.degenerate_positions ? ", rotation from the orientations: the positions are nearly collinear" : "") +
       "); GT path length " + num(e.drift.gt_path_length_m, 2) +
       " m. Definitions: <code>docs/METRICS.md</code>; files: <a href=\"metrics.json\">metrics.json</a>, "
       "<a href=\"metrics.csv\">metrics.csv</a>.</p>\n";
  h += "<h2>Per-step error</h2>\n<p>E<sub>i</sub> = (Q<sub>i</sub><sup>-1</sup>Q<sub>i+1</sub>)<sup>-1</sup>"
       "(P<sub>i</sub><sup>-1</sup>P<sub>i+1</sub>), Q = ground truth, P = estimate; roll/pitch/yaw with R = "
       "Rz(yaw) Ry(pitch) Rx(roll); population std.</p>\n" + step_table(e.step);
  h += "<h2>Relative drift</h2>\n<p>KITTI devkit procedure: a segment starts every " + std::to_string(e.drift.step_frames) +
       " frames, lengths on the GT path; t_rel = |t(E)|/L, r_rel = angle(E)/L, averaged over all segments.</p>\n" +
       drift_table(e.drift);
  h += "<h2>Absolute and relative pose error (evo)</h2>\n" + pose_error_table(e);
  if (e.speed) h += "<h2>Speed and matching</h2>\n<p>From <code>" + escape(e.speed->path) + "</code>.</p>\n" + speed_table(*e.speed);
  h += "<h2>Pictures</h2>\n";
  for (const ReportImage& img : images) {
    const std::string png = read_binary((std::filesystem::path(dir) / img.file).string());
    h += "<figure><a href=\"" + escape(img.file) + "\"><img alt=\"" + escape(img.file) + "\" src=\"data:image/png;base64," +
         base64(png) + "\"></a><figcaption>" + escape(img.caption) + " (<a href=\"" + escape(img.file) + "\">" +
         escape(img.file) + "</a>)</figcaption></figure>\n";
  }
  return h + "</body></html>\n";
}

}  // namespace lvo::eval
