#pragma once
// Speed and matching statistics of one `lvo run`, from its diagnostics.csv and
// run_summary.json (docs/METRICS.md "Speed").
#include <array>
#include <optional>
#include <string>

namespace lvo::eval {

/// The per-stage timing columns of diagnostics.csv, in pipeline order.
inline constexpr std::array<const char*, 7> kStageColumns = {"project_ms", "detect_ms", "match_ms", "lift_ms",
                                                             "reject_ms", "solve_ms",  "total_ms"};

struct RunSpeed {
  std::string path;          ///< the diagnostics.csv read
  size_t scans = 0;          ///< rows
  size_t steps_ok = 0;       ///< status "ok"
  size_t fallbacks = 0;      ///< status "fallback"
  std::array<double, 7> mean_stage_ms{};  ///< mean over all rows, per kStageColumns
  double ms_per_scan = 0;    ///< = mean total_ms (pipeline only, decode excluded)
  double fps = 0;            ///< 1000 / ms_per_scan (0 when no time was measured)
  // Over the rows that have a step (status ok or fallback; the first scan has none):
  double matches_per_scan = 0;
  double lifted_per_scan = 0;
  double inliers_per_scan = 0;
  double inlier_ratio = 0;   ///< mean of the per-scan inliers / lifted (the seed's "TP rate")
};

/// Parses a diagnostics.csv (columns found by header name). Throws InputError naming the
/// file and line for a missing column, a row of the wrong width or a non-number.
RunSpeed read_diagnostics_summary(const std::string& path);

/// `config`, `input` and `wall_s` from an `lvo run` output folder's run_summary.json.
struct RunInfo {
  std::string config;
  std::string input;
  double wall_s = 0;
};
/// nullopt when the file is absent; a malformed file is reported by InputError.
std::optional<RunInfo> read_run_summary(const std::string& path);

}  // namespace lvo::eval
