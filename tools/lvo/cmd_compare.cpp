// `lvo compare -c CONFIG... -i INPUT [--gt GT] -o OUT_DIR`: runs every config on the same input
// (in parallel up to -j), evaluates each, writes the comparison tables and an overlay plot.
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <thread>

#include <spdlog/spdlog.h>

#include "args.hpp"
#include "commands.hpp"
#include "lvo/errors.hpp"
#include "lvo/eval/comparison.hpp"
#include "lvo/eval/eval_plots.hpp"
#include "lvo/eval/report.hpp"
#include "lvo/graph/pipeline_config.hpp"
#include "lvo/runner/runner.hpp"

namespace fs = std::filesystem;

namespace lvo::cli {

// Defined in cmd_eval.cpp: the metric flags are the same for both commands.
std::vector<OptionSpec> eval_metric_options();
eval::EvalOptions eval_options_from(const Args& args);

namespace {

const std::vector<OptionSpec>& compare_options() {
  static const std::vector<OptionSpec> specs = [] {
    std::vector<OptionSpec> s = {
        {"config", 'c', true, "pipeline YAMLs, several after one -c or one per -c", "FILE..."},
        {"input", 'i', true, "recording every config runs on", "PATH"},
        {"meta", 'm', true, "metadata JSON (default: <input stem>.json next to the input)", "JSON"},
        {"gt", 0, true, "ground-truth trajectory (TUM or KITTI); without it only speed and matching are compared", "FILE"},
        {"gt-format", 0, true, "format of the GT file: auto|tum|kitti (default auto)", "F"},
        {"output", 'o', true, "output folder: <config>/ per run, comparison.md/.csv, trajectories_overlay.png", "DIR"},
        {"jobs", 'j', true, "configs run at the same time (default: min(configs, cores))", "N"},
        {"max-scans", 0, true, "stop each run after N scans (default: all)", "N"},
        {"max-missing-columns", 0, true, "drop frames missing more than this fraction of columns (default 0.1)", "F"},
    };
    for (OptionSpec& m : eval_metric_options()) s.push_back(std::move(m));
    s.push_back({"help", 'h', false, "this help", ""});
    return s;
  }();
  return specs;
}

/// Takes every config path out of argv: "-c a b c", "-c a -c b", "--config=a". Args keeps one
/// value per option, so the list is collected here and the rest is parsed normally.
std::vector<std::string> take_config_paths(std::vector<std::string>& argv) {
  std::vector<std::string> configs, rest;
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.rfind("--config=", 0) == 0) {
      configs.push_back(a.substr(9));
    } else if (a == "-c" || a == "--config") {
      const size_t before = configs.size();
      while (i + 1 < argv.size() && !argv[i + 1].empty() && argv[i + 1][0] != '-') configs.push_back(argv[++i]);
      if (configs.size() == before) throw UsageError{"option --config needs at least one FILE"};
    } else {
      rest.push_back(a);
    }
  }
  argv = std::move(rest);
  return configs;
}

/// Row names: the config's file stem, made unique with its parent folder, then a counter.
std::vector<std::string> unique_labels(const std::vector<std::string>& configs) {
  std::vector<std::string> labels;
  std::map<std::string, int> seen;
  for (const std::string& c : configs) seen[fs::path(c).stem().string()]++;
  std::map<std::string, int> used;
  for (const std::string& c : configs) {
    std::string label = fs::path(c).stem().string();
    if (seen[label] > 1) label = fs::path(c).parent_path().filename().string() + "_" + label;
    if (used[label]++ > 0) label += "_" + std::to_string(used[label]);
    labels.push_back(label);
  }
  return labels;
}

/// One config's work: its own registry (plugins found per YAML), config, run and evaluation.
struct Job {
  std::string label;
  std::string config_path;
  std::unique_ptr<host::PluginRegistry> registry;
  PipelineConfig config;
  eval::ComparisonRow row;
  eval::Poses T_world_drawn;  ///< aligned to GT when there is one, else as estimated
  int exit_code = 0;
};

struct Shared {
  std::string input, output_dir, meta;
  uint64_t max_scans = 0;
  double max_missing_columns = 0.1;
  const eval::Trajectory* gt = nullptr;
  eval::EvalOptions eval_options;
};

void run_job(Job& job, const Shared& s) {
  RunOptions options;
  options.input_path = s.input;
  options.output_dir = (fs::path(s.output_dir) / job.label).string();
  options.source.metadata_path = s.meta;
  options.source.max_missing_column_fraction = s.max_missing_columns;
  options.max_scans = s.max_scans;
  options.progress = false;  // several runs at once: a shared progress line would be garbage
  try {
    run_odometry(job.config, options);
    job.row.speed = eval::read_diagnostics_summary(options.output_dir + "/diagnostics.csv");
    const eval::Trajectory est = eval::read_trajectory(options.output_dir + "/trajectory.tum", eval::TrajectoryFormat::Tum);
    job.T_world_drawn = est.T_world_body;
    if (s.gt) {
      eval::Evaluation e = eval::evaluate(*s.gt, est, s.eval_options);
      e.title = job.label + " on " + fs::path(s.input).filename().string();
      e.speed = job.row.speed;
      eval::write_evaluation_report(e, options.output_dir + "/eval");
      job.row.accuracy = eval::summarize_accuracy(e);
      job.T_world_drawn = e.T_world_est_aligned;
    }
    spdlog::info("{}: done", job.label);
  } catch (const InputError& e) {
    job.row.error = e.what();
    job.exit_code = 3;
  } catch (const ConfigError& e) {
    job.row.error = e.what();
    job.exit_code = 2;
  } catch (const std::exception& e) {
    job.row.error = e.what();
    job.exit_code = 1;
  }
  if (!job.row.error.empty()) spdlog::error("{}: {}", job.label, job.row.error);
}

void run_all(std::vector<Job>& jobs, const Shared& shared, size_t workers) {
  std::atomic<size_t> next{0};
  std::vector<std::thread> threads;
  for (size_t w = 0; w < workers; ++w)
    threads.emplace_back([&] {
      for (size_t k = next++; k < jobs.size(); k = next++) run_job(jobs[k], shared);
    });
  for (std::thread& t : threads) t.join();
}

void write_outputs(const std::vector<Job>& jobs, const Shared& s, const eval::Trajectory* gt) {
  std::vector<eval::ComparisonRow> rows;
  std::vector<eval::LabeledTrajectory> drawn;
  for (const Job& j : jobs) {
    rows.push_back(j.row);
    if (!j.T_world_drawn.empty()) drawn.push_back({j.label, j.T_world_drawn});
  }
  const std::string title = "lvo compare on " + fs::path(s.input).filename().string() + (gt ? "" : " (no ground truth)");
  const eval::ComparisonTable table = eval::build_comparison_table(rows);
  const std::string markdown = eval::comparison_markdown(table, title);
  const fs::path out(s.output_dir);
  eval::write_text_file((out / "comparison.md").string(), markdown);
  eval::write_text_file((out / "comparison.csv").string(), eval::comparison_csv(table));
  eval::write_trajectory_overlay((out / "trajectories_overlay.png").string(), title + ": trajectories",
                                 gt ? gt->T_world_body : eval::Poses{}, drawn);
  std::printf("%s", markdown.c_str());
  spdlog::info("tables: {}, {}; overlay: {}", (out / "comparison.md").string(), (out / "comparison.csv").string(),
               (out / "trajectories_overlay.png").string());
}

}  // namespace

int cmd_compare(const std::vector<std::string>& argv_in) {
  std::vector<std::string> argv = argv_in;
  const std::vector<std::string> configs = take_config_paths(argv);
  const Args args(argv, compare_options());
  if (args.has("help")) {
    std::printf("usage: lvo compare -c CONFIG... -i INPUT [--gt GT] -o OUT_DIR [-j N] [options]\n\n"
                "Runs every config on INPUT, evaluates each against GT (docs/METRICS.md) and writes\n"
                "OUT_DIR/comparison.md, comparison.csv and trajectories_overlay.png.\n\n%s",
                format_options(compare_options()).c_str());
    return 0;
  }
  if (!args.positionals().empty()) throw UsageError{"unexpected argument '" + args.positionals().front() + "'"};
  if (configs.empty()) throw UsageError{"missing required option --config"};
  Shared shared;
  shared.input = args.require("input");
  shared.output_dir = args.require("output");
  shared.meta = args.get("meta").value_or("");
  shared.max_scans = static_cast<uint64_t>(std::max(0LL, args.get_int("max-scans", 0)));
  shared.max_missing_columns = args.get_double("max-missing-columns", 0.1);
  shared.eval_options = eval_options_from(args);
  const long long jobs_flag = args.get_int("jobs", 0);
  if (jobs_flag < 0) throw UsageError{"--jobs must not be negative"};

  // Everything that can fail fast does, before the first (possibly long) run starts.
  std::optional<eval::Trajectory> gt;
  if (const auto gt_path = args.get("gt")) {
    eval::TrajectoryFormat format = eval::TrajectoryFormat::Auto;
    try {
      format = eval::parse_trajectory_format(args.get("gt-format").value_or("auto"));
    } catch (const ConfigError& e) {
      throw UsageError{std::string("--gt-format: ") + e.what()};
    }
    gt = eval::read_trajectory(*gt_path, format);
    // A KITTI GT pairs by index and must match the run's length: with --max-scans the runs see
    // only the first N scans, so only the first N GT poses apply.
    if (shared.max_scans > 0 && !gt->has_timestamps() && gt->size() > shared.max_scans) {
      gt->T_world_body.resize(shared.max_scans);
      spdlog::info("--max-scans {}: using the first {} GT poses", shared.max_scans, shared.max_scans);
    }
    shared.gt = &*gt;
  }
  const std::vector<std::string> labels = unique_labels(configs);
  std::vector<Job> jobs(configs.size());
  for (size_t k = 0; k < configs.size(); ++k) {
    jobs[k].label = labels[k];
    jobs[k].config_path = configs[k];
    jobs[k].row.label = labels[k];
    jobs[k].registry = std::make_unique<host::PluginRegistry>();
    jobs[k].config = load_pipeline_config(configs[k], *jobs[k].registry);  // ConfigError -> exit 2
  }
  std::error_code ec;
  fs::create_directories(shared.output_dir, ec);
  if (ec) throw InputError(shared.output_dir + ": cannot create output folder: " + ec.message());

  const size_t cores = std::max(1u, std::thread::hardware_concurrency());
  const size_t workers = std::min(jobs.size(), jobs_flag > 0 ? static_cast<size_t>(jobs_flag) : cores);
  spdlog::info("{} configs on {}, {} at a time", jobs.size(), shared.input, workers);
  run_all(jobs, shared, workers);
  write_outputs(jobs, shared, shared.gt);
  for (const Job& j : jobs)
    if (j.exit_code != 0) return j.exit_code;  // the tables still list every run, failed ones too
  return 0;
}

}  // namespace lvo::cli

LVO_REGISTER_COMMAND("compare", lvo::cli::cmd_compare,
                     "run several configs on one input, compare accuracy/speed: comparison.md/.csv + overlay plot");
