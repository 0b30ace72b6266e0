#pragma once
// The tables of `lvo compare` (the seed's comparison tables): one row per config, columns for
// per-step mean/std per axis, drift, ATE, matches/inliers per scan, inlier ratio, ms per scan.
// Built from plain numbers so they can be tested without running anything.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "lvo/eval/diagnostics_summary.hpp"
#include "lvo/eval/evaluation.hpp"

namespace lvo::eval {

/// The accuracy numbers of one run against GT.
struct AccuracySummary {
  size_t num_poses = 0;
  std::array<AxisStats, 6> step_axis{};  ///< x, y, z [m], roll, pitch, yaw [deg]
  double step_t_rmse_m = 0, step_r_rmse_deg = 0;
  double drift_t_pct = 0, drift_r_deg_per_m = 0;
  double ate_rmse_m = 0;
};
AccuracySummary summarize_accuracy(const Evaluation& e);

struct ComparisonRow {
  std::string label;                       ///< e.g. the config's file stem "orb_intensity"
  std::string error;                       ///< non-empty: the run or its evaluation failed
  std::optional<AccuracySummary> accuracy; ///< absent without GT (or on failure)
  std::optional<RunSpeed> speed;           ///< absent when the run failed
};

/// Which value of a column is best.
enum class Better { Lower, Higher, LowerAbsolute };

/// Which of the Markdown tables a column belongs to.
enum class ColumnGroup { StepError, Drift, Matching };

struct ComparisonColumn {
  std::string key;        ///< CSV header, e.g. "step_x_mean_m"
  std::string header;     ///< Markdown header, e.g. "x mean [m]"
  ColumnGroup group = ColumnGroup::StepError;
  Better better = Better::Lower;
  int decimals = 3;
  std::vector<std::optional<double>> values;  ///< one per row; nullopt = n/a
  std::optional<size_t> best;                 ///< row of the best value (ties: the first)
  std::vector<bool> is_best;                  ///< per row: equal to the best value (all ties marked)
};

struct ComparisonTable {
  std::vector<std::string> labels;  ///< rows
  std::vector<std::string> errors;  ///< per row, empty when it ran
  std::vector<ComparisonColumn> columns;
};

/// Accuracy columns appear when any row has accuracy; matching and speed columns when any row
/// has speed. Best values are marked over the rows that have a value.
ComparisonTable build_comparison_table(const std::vector<ComparisonRow>& rows);

/// Markdown: one table per column group (per-step error, drift/ATE, matching/speed), best
/// values in bold; when the labels form a "<method>_<data>" grid (klt_ambient, orb_range, ...),
/// also drift, ATE, inlier ratio and ms/scan as method x data tables; failed runs listed below.
std::string comparison_markdown(const ComparisonTable& table, const std::string& title);
/// CSV: header "config,status,<column keys>", one row per config, then a row "best" naming the
/// best config of each column (ties joined with ';').
std::string comparison_csv(const ComparisonTable& table);

}  // namespace lvo::eval
