#include <cstdio>
#include <filesystem>

#include <spdlog/spdlog.h>

#include "args.hpp"
#include "commands.hpp"
#include "lvo/graph/pipeline_config.hpp"
#include "lvo/runner/runner.hpp"

namespace lvo::cli {

namespace {
const std::vector<OptionSpec>& run_options() {
  static const std::vector<OptionSpec> specs = {
      {"config", 'c', true, "pipeline YAML (e.g. configs/default.yaml)", "FILE"},
      {"input", 'i', true, "input: Ouster pcap, ROS1 bag, KITTI/PCD/PLY folder, or udp://HOST:PORT (live sensor)", "PATH"},
      {"format", 0, true, "input format instead of detecting it: pcap|bag|kitti|pcd|ply|udp", "FMT"},
      {"topic", 0, true, "bag topic (default: first PointCloud2 topic, else first lidar packet topic)", "TOPIC"},
      {"staggered", 0, true, "PointCloud2 columns: auto (detect), yes, no (default auto)", "MODE"},
      {"beam-rows", 0, true, "organizing KITTI/PCD/PLY clouds: rows (default kitti 64, else 128)", "N"},
      {"beam-columns", 0, true, "organizing clouds: columns (default 1024)", "N"},
      {"beam-fov-up", 0, true, "organizing clouds: top row elevation, deg (default kitti 2, else 22.5)", "DEG"},
      {"beam-fov-down", 0, true, "organizing clouds: bottom row elevation, deg (default kitti -24.8, else -22.5)", "DEG"},
      {"beam-rate", 0, true, "organizing clouds: scan rate for timestamps without times.txt (default 10)", "HZ"},
      {"idle-timeout", 0, true, "udp://: end the run after this many seconds without packets (default: until Ctrl-C)", "S"},
      {"meta", 'm', true, "metadata JSON (default: <input stem>.json next to the input)", "JSON"},
      {"output", 'o', true, "output folder (created): trajectory.tum, trajectory.kitti, diagnostics.csv", "DIR"},
      {"max-scans", 0, true, "stop after N scans (default: all)", "N"},
      {"max-missing-columns", 0, true, "drop frames missing more than this fraction of columns (default 0.1)", "F"},
      {"map", 0, true, "also write a voxel map of all scans at the estimated poses (binary PLY)", "PLY"},
      {"map-voxel", 0, true, "map voxel edge in metres (default 0.1; grows to stay within --map-max-points)", "M"},
      {"map-max-points", 0, true, "memory bound of the map (default 2000000)", "N"},
      {"threads", 0, true, "1 (default) or 2: decode + projection of the next scan overlap the current one (same results)", "T"},
      {"no-progress", 0, false, "never draw the progress line", ""},
      {"help", 'h', false, "this help", ""},
  };
  return specs;
}
}  // namespace

int cmd_run(const std::vector<std::string>& argv) {
  const Args args(argv, run_options());
  if (args.has("help")) {
    std::printf("usage: lvo run -c CONFIG -i INPUT [-m META.json] -o OUT_DIR\n\n%s", format_options(run_options()).c_str());
    return 0;
  }
  if (!args.positionals().empty()) throw UsageError{"unexpected argument '" + args.positionals().front() + "'"};
  RunOptions options;
  const std::string config_path = args.require("config");
  options.input_path = args.require("input");
  options.output_dir = args.require("output");
  options.source.metadata_path = args.get("meta").value_or("");
  options.source.max_missing_column_fraction = args.get_double("max-missing-columns", 0.1);
  options.source.format = args.get("format").value_or("");
  options.source.topic = args.get("topic").value_or("");
  options.source.staggered = args.get("staggered").value_or("auto");
  options.source.beam_model.rows = static_cast<int>(args.get_int("beam-rows", 0));
  options.source.beam_model.columns = static_cast<int>(args.get_int("beam-columns", 0));
  options.source.beam_model.fov_up_deg = args.get_double("beam-fov-up", options.source.beam_model.fov_up_deg);
  options.source.beam_model.fov_down_deg = args.get_double("beam-fov-down", options.source.beam_model.fov_down_deg);
  options.source.beam_model.frame_rate_hz = args.get_double("beam-rate", 0.0);
  options.source.live_idle_timeout_s = args.get_double("idle-timeout", 0.0);
  options.max_scans = static_cast<uint64_t>(std::max(0LL, args.get_int("max-scans", 0)));
  options.progress = !args.has("no-progress");
  options.threads = static_cast<int>(args.get_int("threads", 1));
  if (options.threads != 1 && options.threads != 2) throw UsageError{"--threads must be 1 or 2"};
  options.map_path = args.get("map").value_or("");
  options.map_voxel_m = args.get_double("map-voxel", 0.1);
  options.map_max_points = static_cast<size_t>(std::max(1LL, args.get_int("map-max-points", 2'000'000)));
  if (!(options.map_voxel_m > 0)) throw UsageError{"--map-voxel must be > 0"};

  host::PluginRegistry registry;
  const PipelineConfig config = load_pipeline_config(config_path, registry);
  const RunSummary s = run_odometry(config, options);
  const double ms_per_scan = s.scans ? s.pipeline_ms_total / s.scans : 0.0;
  spdlog::info("{} scans ({} ok, {} fallback) in {:.2f} s; pipeline {:.2f} ms/scan ({:.0f} scans/s)", s.scans, s.steps_ok,
               s.fallbacks, s.wall_s, ms_per_scan, ms_per_scan > 0 ? 1000.0 / ms_per_scan : 0.0);
  std::printf("%s\n", (std::filesystem::path(options.output_dir) / "trajectory.tum").string().c_str());
  return 0;
}

}  // namespace lvo::cli

LVO_REGISTER_COMMAND("run", lvo::cli::cmd_run, "run a pipeline on a recording: trajectory.tum/.kitti + diagnostics.csv");
