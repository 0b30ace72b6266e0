// `lvo eval --gt GT --est EST [-o REPORT_DIR]`: accuracy (and speed) of one estimated
// trajectory; definitions in docs/METRICS.md.
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <spdlog/spdlog.h>

#include "args.hpp"
#include "commands.hpp"
#include "lvo/errors.hpp"
#include "lvo/eval/evaluation.hpp"
#include "lvo/eval/report.hpp"

namespace lvo::cli {

/// The metric flags `lvo eval` and `lvo compare` share (compare declares these two; one
/// definition keeps the flags and their defaults identical in both commands).
std::vector<OptionSpec> eval_metric_options();
eval::EvalOptions eval_options_from(const Args& args);

std::vector<OptionSpec> eval_metric_options() {
  return {
      {"by-index", 0, false, "associate pose i with pose i (default: by timestamp when both files have stamps)", ""},
      {"t-max-diff", 0, true, "timestamp association tolerance (default 0.01)", "S"},
      {"t-offset", 0, true, "added to the estimate's timestamps before associating (default 0)", "S"},
      {"interpolate", 0, false,
       "by timestamp: the GT pose at each estimate's stamp, interpolated between the GT poses around it "
       "(instead of the nearest GT pose within --t-max-diff)", ""},
      {"t-max-gap", 0, true, "with --interpolate: the GT poses around a stamp at most this far apart (default 0.2)", "S"},
      {"align", 0, true, "alignment before ATE: none|origin|se3|sim3 (default se3, Umeyama)", "MODE"},
      {"n-to-align", 0, true, "align on the first N poses only (default: all)", "N"},
      {"segments", 0, true, "drift segment lengths, comma-separated (default 10,20,...,80)", "M,M,..."},
      {"kitti", 0, false, "KITTI devkit segment lengths 100,200,...,800 m", ""},
      {"drift-step", 0, true, "drift: a segment starts every N frames (default 10, the devkit's)", "N"},
      {"rpe-delta", 0, true, "RPE pair distance (default 1)", "D"},
      {"rpe-unit", 0, true, "RPE delta unit: f (frames) | m (metres, on the estimate's path) (default f)", "U"},
      {"rpe-all-pairs", 0, false, "RPE: every pose starts a pair (default: non-overlapping, as evo)", ""},
  };
}

namespace {

std::vector<double> parse_lengths_m(const std::string& text) {
  std::vector<double> lengths;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    try {
      size_t pos = 0;
      const double v = std::stod(item, &pos);
      if (pos == item.size() && v > 0) {
        lengths.push_back(v);
        continue;
      }
    } catch (const std::exception&) {
    }
    throw UsageError{"--segments: '" + item + "' is not a positive length in metres (e.g. --segments 10,20,40)"};
  }
  if (lengths.empty()) throw UsageError{"--segments: no length given"};
  return lengths;
}

size_t non_negative(const Args& args, const std::string& name, long long fallback) {
  const long long v = args.get_int(name, fallback);
  if (v < 0) throw UsageError{"option --" + name + " must not be negative"};
  return static_cast<size_t>(v);
}

const std::vector<OptionSpec>& eval_options() {
  static const std::vector<OptionSpec> specs = [] {
    std::vector<OptionSpec> s = {
        {"gt", 0, true, "ground-truth trajectory (TUM or KITTI)", "FILE"},
        {"est", 0, true, "estimated trajectory, e.g. OUT/trajectory.tum of `lvo run`", "FILE"},
        {"output", 'o', true, "report folder (created): metrics.json, metrics.csv, *.png, report.html", "DIR"},
        {"format", 0, true, "format of both files: auto|tum|kitti (default auto: by column count)", "F"},
        {"gt-format", 0, true, "format of the GT file (overrides --format)", "F"},
        {"est-format", 0, true, "format of the estimate (overrides --format)", "F"},
        {"diagnostics", 0, true, "diagnostics.csv of the run (default: the one next to --est, if any)", "CSV"},
        {"title", 0, true, "title of the pictures (default: config and input from run_summary.json)", "TEXT"},
    };
    for (OptionSpec& m : eval_metric_options()) s.push_back(std::move(m));
    s.push_back({"help", 'h', false, "this help", ""});
    return s;
  }();
  return specs;
}

eval::TrajectoryFormat format_option(const Args& args, const std::string& name) {
  const std::string word = args.get(name).value_or(args.get("format").value_or("auto"));
  try {
    return eval::parse_trajectory_format(word);
  } catch (const ConfigError& e) {
    throw UsageError{"--" + name + ": " + e.what()};
  }
}

}  // namespace

eval::EvalOptions eval_options_from(const Args& args) {
  eval::EvalOptions o;
  if (args.has("by-index")) o.association.mode = eval::AssociationMode::Index;
  o.association.max_time_diff_s = args.get_double("t-max-diff", o.association.max_time_diff_s);
  if (!(o.association.max_time_diff_s >= 0)) throw UsageError{"--t-max-diff must not be negative"};
  o.association.time_offset_s = args.get_double("t-offset", 0.0);
  o.association.interpolate_gt = args.has("interpolate");
  o.association.max_gt_gap_s = args.get_double("t-max-gap", o.association.max_gt_gap_s);
  if (!(o.association.max_gt_gap_s >= 0)) throw UsageError{"--t-max-gap must not be negative"};
  if (o.association.interpolate_gt && args.has("by-index")) throw UsageError{"--interpolate and --by-index exclude each other"};
  try {
    o.align = eval::parse_align_mode(args.get("align").value_or("se3"));
    o.rpe.unit = eval::parse_delta_unit(args.get("rpe-unit").value_or("f"));
  } catch (const ConfigError& e) {
    throw UsageError{e.what()};
  }
  o.n_to_align = non_negative(args, "n-to-align", 0);
  if (args.has("kitti") && args.has("segments")) throw UsageError{"--kitti and --segments exclude each other"};
  if (args.has("kitti")) o.segment_lengths_m = eval::kitti_segment_lengths_m();
  if (const auto s = args.get("segments")) o.segment_lengths_m = parse_lengths_m(*s);
  o.drift_step_frames = non_negative(args, "drift-step", 10);
  if (o.drift_step_frames == 0) throw UsageError{"--drift-step must be at least 1"};
  o.rpe.delta = args.get_double("rpe-delta", 1.0);
  if (!(o.rpe.delta > 0)) throw UsageError{"--rpe-delta must be positive"};
  if (o.rpe.unit == eval::DeltaUnit::Frames && o.rpe.delta != static_cast<double>(static_cast<long long>(o.rpe.delta)))
    throw UsageError{"--rpe-delta in frames must be a whole number"};
  o.rpe.all_pairs = args.has("rpe-all-pairs");
  return o;
}

int cmd_eval(const std::vector<std::string>& argv) {
  const Args args(argv, eval_options());
  if (args.has("help")) {
    std::printf("usage: lvo eval --gt GT --est EST [-o REPORT_DIR] [options]\n\n"
                "Per-step error, relative drift, ATE and RPE of EST against GT (definitions: docs/METRICS.md),\n"
                "plus the run's speed when its diagnostics.csv is next to EST.\n\n%s",
                format_options(eval_options()).c_str());
    return 0;
  }
  if (!args.positionals().empty()) throw UsageError{"unexpected argument '" + args.positionals().front() + "'"};
  const std::string gt_path = args.require("gt"), est_path = args.require("est");
  const eval::EvalOptions options = eval_options_from(args);
  const eval::Trajectory gt = eval::read_trajectory(gt_path, format_option(args, "gt-format"));
  const eval::Trajectory est = eval::read_trajectory(est_path, format_option(args, "est-format"));

  eval::Evaluation e = eval::evaluate(gt, est, options);
  if (const auto title = args.get("title")) e.title = *title;
  std::optional<std::string> diagnostics = args.get("diagnostics");
  if (!diagnostics) diagnostics = eval::diagnostics_next_to(est_path);
  if (diagnostics) e.speed = eval::read_diagnostics_summary(*diagnostics);
  if (e.drift.count == 0)
    spdlog::warn("no drift segment: the GT path ({:.1f} m) is shorter than every segment length; drift is null",
                 e.drift.gt_path_length_m);
  std::printf("%s", eval::format_summary_table(e).c_str());
  if (const auto dir = args.get("output")) {
    eval::write_evaluation_report(e, *dir);
    spdlog::info("report: {}", (std::filesystem::path(*dir) / "report.html").string());
  }
  return 0;
}

}  // namespace lvo::cli

LVO_REGISTER_COMMAND("eval", lvo::cli::cmd_eval,
                     "accuracy of a trajectory against ground truth: tables, metrics.json/csv, pictures, report.html");
