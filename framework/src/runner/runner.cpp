#include "lvo/runner/runner.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>

#include <spdlog/spdlog.h>

#include "lvo/errors.hpp"
#include "lvo/map/voxel_map.hpp"
#include "lvo/pipeline/pipeline.hpp"
#include "lvo/runner/motion_model.hpp"
#include "lvo/runner/trajectory_writers.hpp"
#include "runner/progress.hpp"

namespace fs = std::filesystem;

namespace lvo {

namespace {

/// run_summary.json, written to a temporary file and renamed so it is complete or absent.
void write_summary(const std::string& dir, const PipelineConfig& config, const RunOptions& options, const RunSummary& s) {
  const std::string tmp = dir + "/run_summary.json.tmp";
  {
    std::ofstream out(tmp);
    const double ms_per_scan = s.scans ? s.pipeline_ms_total / s.scans : 0.0;
    out << "{\n  \"config\": \"" << config.file << "\",\n  \"input\": \"" << options.input_path << "\",\n"
        << "  \"scans\": " << s.scans << ",\n  \"steps_ok\": " << s.steps_ok << ",\n  \"fallbacks\": " << s.fallbacks
        << ",\n  \"wall_s\": " << s.wall_s << ",\n  \"pipeline_ms_per_scan\": " << ms_per_scan << "\n}\n";
  }
  fs::rename(tmp, dir + "/run_summary.json");
}

}  // namespace

RunSummary run_odometry(const PipelineConfig& config, const RunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  std::error_code ec;
  fs::create_directories(options.output_dir, ec);
  if (ec) throw InputError(options.output_dir + ": cannot create output folder: " + ec.message());

  Pipeline pipeline(config);  // plugins refuse bad params here, before any file is touched
  auto source = open_scan_source(options.input_path, options.source);
  spdlog::info("input: {}", source->describe());
  spdlog::info("config: {} ({} nodes, output '{}')", config.file, config.nodes.size(), config.output_node);

  TrajectoryWriter trajectory(options.output_dir);
  DiagnosticsWriter diagnostics(options.output_dir);
  ConstantVelocity motion;
  Progress progress(options.progress);
  RunSummary summary;
  std::optional<VoxelMap> map;
  if (!options.map_path.empty()) map.emplace(options.map_voxel_m, options.map_max_points);

  Eigen::Matrix4d T_world_sensor = Eigen::Matrix4d::Identity();
  double t_prev_s = 0.0;
  while (options.max_scans == 0 || summary.scans < options.max_scans) {
    std::optional<LidarScan> scan = source->next();
    if (!scan) break;
    const uint64_t index = scan->scan_index;
    const double t_s = static_cast<double>(scan->timestamp_ns()) * 1e-9;
    const double dt_s = summary.scans ? t_s - t_prev_s : 0.0;
    const std::optional<Eigen::Matrix4d> predicted = motion.predict(dt_s);

    StepResult step = pipeline.process(std::move(*scan), predicted);
    summary.pipeline_ms_total += step.times.total_ms;
    std::string status = "first";
    if (step.has_step && step.ok) {
      status = "ok";
      ++summary.steps_ok;
      motion.update(step.T_prev_cur, dt_s);
    } else if (step.has_step) {
      // Never an unflagged identity: predict from the last good motion (identity only if none yet).
      status = "fallback";
      ++summary.fallbacks;
      step.T_prev_cur = predicted.value_or(Eigen::Matrix4d::Identity());
      spdlog::warn("scan {}: step failed ({}); using the constant-velocity prediction", index, step.failure);
    }
    T_world_sensor = T_world_sensor * step.T_prev_cur;
    trajectory.write(t_s, T_world_sensor);
    if (map) map->insert(*pipeline.last_scan(), T_world_sensor);
    diagnostics.write(index, t_s, status, step);
    ++summary.scans;
    t_prev_s = t_s;
    progress.update(summary.scans, summary.fallbacks);
  }
  progress.finish();
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (summary.scans == 0) throw InputError(options.input_path + ": no complete scan in the input");
  write_summary(options.output_dir, config, options, summary);
  if (map) {
    const std::string tmp = options.map_path + ".tmp";
    map->write_ply(tmp);
    fs::rename(tmp, options.map_path);  // complete or absent, never half a file
    spdlog::info("map: {} points at {:.2f} m voxels -> {}", map->size(), map->voxel_size_m(), options.map_path);
  }
  return summary;
}

}  // namespace lvo
