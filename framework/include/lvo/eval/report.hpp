#pragma once
// The evaluation report: the stdout table, metrics.json, metrics.csv and report.html
// (docs/METRICS.md "Outputs").
#include <string>
#include <vector>

#include "lvo/eval/eval_plots.hpp"
#include "lvo/eval/evaluation.hpp"

namespace lvo::eval {

/// One scalar of the report. The key is the metrics.json top-level key and the metrics.csv row.
struct MetricEntry {
  std::string key;    ///< e.g. "ate_rmse_m"
  double value = 0;   ///< NaN = not available (null in JSON, empty in CSV)
  std::string unit;   ///< "m", "deg", "%", "deg/m", "ms", "1/s", "" (a count or a ratio)
};

/// Every scalar, in report order: counts, ATE, per-step, drift (overall and per length), RPE,
/// speed (only when e.speed is set).
std::vector<MetricEntry> flat_metrics(const Evaluation& e);

/// The human table printed by `lvo eval`.
std::string format_summary_table(const Evaluation& e);

/// metrics.json text: the flat_metrics keys at the top level plus nested detail objects.
std::string metrics_json(const Evaluation& e);
/// metrics.csv text: header "metric,value,unit", one row per flat_metrics entry.
std::string metrics_csv(const Evaluation& e);
/// report.html text; the PNGs (already in `dir`) are embedded as data URIs and linked by name.
std::string report_html(const Evaluation& e, const std::string& dir, const std::vector<ReportImage>& images);

/// Writes `text` to `path`; throws InputError naming the path on failure.
void write_text_file(const std::string& path, const std::string& text);

/// Creates `dir` and writes metrics.json, metrics.csv, the PNGs and report.html into it.
void write_evaluation_report(const Evaluation& e, const std::string& dir);

}  // namespace lvo::eval
