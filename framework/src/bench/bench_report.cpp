// Statistics and the two renderings (text table, JSON) of a BenchResult.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>

#include "lvo/bench/bench.hpp"

namespace lvo::bench {

namespace {

// Order in which stages are printed: the data path.
const char* const kStageOrder[] = {"decode", "project", "detect", "match", "lift", "reject", "solve", "total"};

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    out += c;
  }
  return out + "\"";
}

std::string num(double x, int digits = 3) {
  if (!std::isfinite(x)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

const Stat& stage(const BenchResult& r, const char* name) {
  static const Stat empty;
  const auto it = r.stages.find(name);
  return it == r.stages.end() ? empty : it->second;
}

}  // namespace

Stat stat_of(std::vector<double> v) {
  Stat s;
  s.count = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  s.median_ms = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  // Nearest rank: the smallest value with at least 95 % of the samples at or below it.
  const size_t rank = static_cast<size_t>(std::ceil(0.95 * static_cast<double>(n)));
  s.p95_ms = v[std::clamp<size_t>(rank, 1, n) - 1];
  s.mean_ms = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(n);
  return s;
}

// Top-level keys: total_ms_median, total_ms_p95, decode_ms_median, scans_per_s, peak_rss_mb
// (the issue's), then the context; "stages" has {median_ms, p95_ms, mean_ms, count} per stage.
std::string bench_json(const BenchResult& r) {
  std::ostringstream o;
  o << "{\n"
    << "  \"total_ms_median\": " << num(stage(r, "total").median_ms) << ",\n"
    << "  \"total_ms_p95\": " << num(stage(r, "total").p95_ms) << ",\n"
    << "  \"decode_ms_median\": " << num(stage(r, "decode").median_ms) << ",\n"
    << "  \"scans_per_s\": " << num(r.scans_per_s, 1) << ",\n"
    << "  \"peak_rss_mb\": " << num(r.peak_rss_mb, 1) << ",\n"
    << "  \"config\": " << json_string(r.config) << ",\n"
    << "  \"input\": " << json_string(r.input) << ",\n"
    << "  \"mode\": " << json_string(r.mode) << ",\n"
    << "  \"machine\": " << json_string(r.machine) << ",\n"
    << "  \"threads\": " << r.threads << ",\n"
    << "  \"opencv_threads\": " << r.opencv_threads << ",\n"
    << "  \"repeat\": " << r.repeat << ",\n"
    << "  \"scans\": " << r.scans << ",\n"
    << "  \"steps\": " << r.steps << ",\n"
    << "  \"fallbacks\": " << r.fallbacks << ",\n"
    << "  \"wall_s\": " << num(r.wall_s) << ",\n"
    << "  \"cpu_s\": " << num(r.cpu_s) << ",\n"
    << "  \"cpu_ms_per_scan\": " << num(r.scans ? 1000.0 * r.cpu_s / static_cast<double>(r.scans) : 0.0) << ",\n"
    << "  \"input_mb\": " << num(r.input_mb, 1) << ",\n"
    << "  \"rss_after_first_pass_mb\": " << num(r.rss_after_first_pass_mb, 1) << ",\n"
    << "  \"rss_end_mb\": " << num(r.rss_end_mb, 1) << ",\n"
    << "  \"rss_by_pass_mb\": [";
  for (size_t i = 0; i < r.rss_by_pass_mb.size(); ++i)
    o << (i ? ", " : "") << "[" << r.rss_by_pass_mb[i].first << ", " << num(r.rss_by_pass_mb[i].second, 1) << "]";
  o << "],\n"
    << "  \"loadavg_start\": " << num(r.loadavg_start, 2) << ",\n"
    << "  \"loadavg_end\": " << num(r.loadavg_end, 2) << ",\n"
    << "  \"step_errors\": ";
  if (r.has_step_errors)
    o << "{\"rotation_deg_median\": " << num(r.step_rotation_error_deg_median, 5) << ", \"rotation_deg_max\": "
      << num(r.step_rotation_error_deg_max, 5) << ", \"translation_m_median\": " << num(r.step_translation_error_m_median, 5)
      << ", \"translation_m_max\": " << num(r.step_translation_error_m_max, 5) << "},\n";
  else
    o << "null,\n";
  o << "  \"stages\": {";
  bool first = true;
  for (const char* name : kStageOrder) {
    const Stat& s = stage(r, name);
    o << (first ? "\n" : ",\n") << "    " << json_string(name) << ": {\"median_ms\": " << num(s.median_ms)
      << ", \"p95_ms\": " << num(s.p95_ms) << ", \"mean_ms\": " << num(s.mean_ms) << ", \"count\": " << s.count << "}";
    first = false;
  }
  o << "\n  }\n}\n";
  return o.str();
}

std::string bench_text(const BenchResult& r) {
  std::ostringstream o;
  char line[256];
  o << "lvo bench: " << r.config << " on " << r.input << "\n"
    << "  " << r.machine << "; " << r.threads << " thread(s), OpenCV threads " << r.opencv_threads << ", " << r.mode
    << ", " << r.repeat << " pass(es), " << r.scans << " scans, " << r.steps << " steps, " << r.fallbacks << " fallbacks\n";
  std::snprintf(line, sizeof line, "  %-8s %10s %10s %10s\n", "stage", "median_ms", "p95_ms", "mean_ms");
  o << line;
  for (const char* name : kStageOrder) {
    const Stat& s = stage(r, name);
    std::snprintf(line, sizeof line, "  %-8s %10.3f %10.3f %10.3f\n", name, s.median_ms, s.p95_ms, s.mean_ms);
    o << line;
  }
  std::snprintf(line, sizeof line,
                "  %.1f scans/s (wall %.3f s, CPU %.3f s = %.3f ms/scan), peak RSS %.1f MB (input %.1f MB; RSS after pass 1 %.1f, at "
                "end %.1f), load %.2f -> %.2f\n",
                r.scans_per_s, r.wall_s, r.cpu_s, r.scans ? 1000.0 * r.cpu_s / static_cast<double>(r.scans) : 0.0,
                r.peak_rss_mb, r.input_mb, r.rss_after_first_pass_mb, r.rss_end_mb,
                r.loadavg_start, r.loadavg_end);
  o << line;
  if (r.rss_by_pass_mb.size() > 1) {
    o << "  RSS after pass";
    for (const auto& [pass, mb] : r.rss_by_pass_mb) {
      std::snprintf(line, sizeof line, " %d: %.1f MB;", pass, mb);
      o << line;
    }
    o << "\n";
  }
  if (r.has_step_errors) {
    std::snprintf(line, sizeof line,
                  "  step error vs the reference: rotation median %.4f deg (max %.4f), translation median "
                  "%.4f m (max %.4f)\n",
                  r.step_rotation_error_deg_median, r.step_rotation_error_deg_max, r.step_translation_error_m_median,
                  r.step_translation_error_m_max);
    o << line;
  }
  o << "  (decode: per scan, packets -> destaggered scan with xyz, "
    << (r.mode == "stream" ? "inside the loop" : "before the loop (preloaded)")
    << "; other stages: per step, the runner's diagnostics timing)\n";
  return o.str();
}

}  // namespace lvo::bench
