// `lvo demo`: the README's first command ends here. Simulates (once; cached) a short handheld
// walk through the urban scene with exact ground truth, runs the default pipeline on it,
// evaluates the trajectory (ATE, per-step error, drift, speed) and writes the report. Needs
// nothing outside the checkout.
#include <cstdio>
#include <filesystem>

#include <unistd.h>

#include <spdlog/spdlog.h>

#include "args.hpp"
#include "commands.hpp"
#include "lvo/eval/evaluation.hpp"
#include "lvo/eval/report.hpp"
#include "lvo/graph/pipeline_config.hpp"
#include "lvo/runner/runner.hpp"
#include "lvo/sim/recording.hpp"

namespace fs = std::filesystem;

namespace lvo::cli {

namespace {

const std::vector<OptionSpec>& demo_options() {
  static const std::vector<OptionSpec> specs = {
      {"config", 'c', true, "pipeline YAML (default: configs/default.yaml of this checkout)", "FILE"},
      {"output", 'o', true, "output folder (default: out/demo)", "DIR"},
      {"scans", 'n', true, "length of the simulated walk in scans (default 150, 15 s)", "N"},
      {"seed", 's', true, "seed of the simulated recording (default 1)", "S"},
      {"regenerate", 0, false, "simulate again even if the cached recording is complete", ""},
      {"help", 'h', false, "this help", ""},
  };
  return specs;
}

/// The cached recording: <out>/sim-urban-walk-<N>-<seed>, simulated when absent or incomplete.
sim::SimOptions demo_recording(const fs::path& out, uint64_t scans, uint64_t seed, bool regenerate) {
  sim::SimOptions o;
  o.scene = sim::SceneKind::Urban;
  o.trajectory = sim::TrajectoryKind::Walk;
  o.scans = scans;
  o.seed = seed;
  o.output_dir = (out / ("sim-urban-walk-" + std::to_string(scans) + "-" + std::to_string(seed))).string();
  if (!regenerate && sim::recording_is_complete(o.output_dir, o)) {
    spdlog::info("recording: {} (cached; --regenerate to simulate again)", o.output_dir);
    return o;
  }
  spdlog::info("simulating {} scans of a handheld walk through the urban scene -> {}", scans, o.output_dir);
  const bool tty = ::isatty(STDERR_FILENO);
  const sim::SimSummary s = sim::write_recording(o, [tty](uint64_t done, uint64_t total) {
    if (tty) std::fprintf(stderr, "\rsimulating scan %llu/%llu", static_cast<unsigned long long>(done),
                          static_cast<unsigned long long>(total));
  });
  if (tty) std::fprintf(stderr, "\n");
  spdlog::info("simulated in {:.1f} s ({:.1f} scans/s)", s.seconds_total, s.scans / s.seconds_total);
  return o;
}

void print_headline(const eval::Evaluation& e, const std::string& config, const sim::SimOptions& rec,
                    const RunSummary& run, const fs::path& out) {
  std::printf("\nlidarvo demo: %s on a simulated handheld urban walk (%llu scans, %.1f m, seed %llu)\n", config.c_str(),
              static_cast<unsigned long long>(rec.scans), e.drift.gt_path_length_m,
              static_cast<unsigned long long>(rec.seed));
  std::printf("  steps:          %llu ok, %llu fallback\n", static_cast<unsigned long long>(run.steps_ok),
              static_cast<unsigned long long>(run.fallbacks));
  std::printf("  ATE:            %.3f m RMSE (SE3-aligned), max %.3f m\n", e.ape.t.rmse, e.ape.t.max);
  std::printf("  per-step error: %.4f m, %.3f deg RMSE\n", e.step.t_rmse_m, e.step.r_rmse_deg);
  if (e.drift.count > 0)
    std::printf("  drift:          %.2f %%, %.4f deg/m (%zu segments of 10..80 m)\n", e.drift.t_pct, e.drift.r_deg_per_m,
                e.drift.count);
  else
    std::printf("  drift:          n/a (path shorter than the shortest segment)\n");
  if (e.speed)
    std::printf("  speed:          %.1f fps (%.2f ms per scan, pipeline after decode)\n", e.speed->fps,
                e.speed->ms_per_scan);
  std::printf("output: %s\n  trajectory  %s\n  report      %s\n  plots       %s/*.png\n  recording   %s\n",
              out.string().c_str(), (out / "run" / "trajectory.tum").string().c_str(),
              (out / "report" / "report.html").string().c_str(), (out / "report").string().c_str(),
              rec.output_dir.c_str());
}

}  // namespace

int cmd_demo(const std::vector<std::string>& argv) {
  const Args args(argv, demo_options());
  if (args.has("help")) {
    std::printf("usage: lvo demo [-c CONFIG] [-o DIR] [--scans N] [--seed S] [--regenerate]\n\n"
                "Simulates a handheld walk through a city block (cached in DIR), runs the pipeline on it and scores it\n"
                "against the exact ground truth: DIR/run/ (trajectory, diagnostics), DIR/report/ (metrics, plots,\n"
                "report.html).\n\n%s",
                format_options(demo_options()).c_str());
    return 0;
  }
  if (!args.positionals().empty()) throw UsageError{"unexpected argument '" + args.positionals().front() + "'"};
  const long long scans = args.get_int("scans", 150);
  if (scans < 2 || scans > 100000) throw UsageError{"--scans must be in 2..100000"};
  const long long seed = args.get_int("seed", 1);
  if (seed < 0) throw UsageError{"--seed must not be negative"};
  const std::string config_path =
      args.get("config").value_or((fs::path(LVO_SOURCE_DIR) / "configs" / "default.yaml").string());
  const fs::path out = args.get("output").value_or("out/demo");

  host::PluginRegistry registry;
  const PipelineConfig config = load_pipeline_config(config_path, registry);  // bad configs fail before simulating
  const sim::SimOptions rec =
      demo_recording(out, static_cast<uint64_t>(scans), static_cast<uint64_t>(seed), args.has("regenerate"));
  const sim::RecordingFiles files = sim::recording_files(rec.output_dir);

  RunOptions run;
  run.input_path = files.pcap;
  run.output_dir = (out / "run").string();
  run.progress = true;
  const RunSummary summary = run_odometry(config, run);

  const std::string est_path = (out / "run" / "trajectory.tum").string();
  eval::Evaluation e = eval::evaluate(eval::read_trajectory(files.gt_tum), eval::read_trajectory(est_path), {});
  e.title = fs::path(config_path).stem().string() + " on the simulated urban walk (" + std::to_string(scans) + " scans)";
  if (const auto diagnostics = eval::diagnostics_next_to(est_path)) e.speed = eval::read_diagnostics_summary(*diagnostics);
  eval::write_evaluation_report(e, (out / "report").string());
  print_headline(e, config_path, rec, summary, out);
  return 0;
}

}  // namespace lvo::cli

LVO_REGISTER_COMMAND("demo", lvo::cli::cmd_demo,
                     "simulate a city walk with ground truth, run the default pipeline on it and score it");
