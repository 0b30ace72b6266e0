#include "lvo/runner/runner.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <utility>

#include <Eigen/LU>
#include <spdlog/spdlog.h>

#include "lvo/errors.hpp"
#include "lvo/map/voxel_map.hpp"
#include "lvo/pipeline/pipeline.hpp"
#include "lvo/runner/odometry.hpp"
#include "lvo/runner/trajectory_writers.hpp"
#include "eval/json_writer.hpp"
#include "runner/pipelined_run.hpp"
#include "runner/progress.hpp"

namespace fs = std::filesystem;

namespace lvo {

namespace {

/// run_summary.json, written to a temporary file and renamed so it is complete or absent.
void write_summary(const std::string& dir, const PipelineConfig& config, const RunOptions& options, const RunSummary& s) {
  const std::string tmp = dir + "/run_summary.json.tmp";
  eval::JsonWriter json;  // escapes the paths (a quote or backslash in a file name stays valid JSON)
  json.begin_object();
  json.string("config", config.file);
  json.string("input", options.input_path);
  json.integer("scans", static_cast<long long>(s.scans));
  json.integer("steps_ok", static_cast<long long>(s.steps_ok));
  json.integer("fallbacks", static_cast<long long>(s.fallbacks));
  json.number("wall_s", s.wall_s);
  json.number("pipeline_ms_per_scan", s.scans ? s.pipeline_ms_total / s.scans : 0.0);
  json.end_object();
  {
    std::ofstream out(tmp);
    out << json.text() << "\n";
    if (!out) throw InputError(tmp + ": write failed");
  }
  fs::rename(tmp, dir + "/run_summary.json");
}

}  // namespace

RunSummary run_odometry(const PipelineConfig& config, const RunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  std::error_code ec;
  fs::create_directories(options.output_dir, ec);
  if (ec) throw InputError(options.output_dir + ": cannot create output folder: " + ec.message());

  // Plugins refuse bad params here, before any file is touched.
  const auto odometry_ptr = std::make_unique<Odometry>(config);
  auto source = open_scan_source(options.input_path, options.source);
  spdlog::info("input: {}", source->describe());
  spdlog::info("config: {} ({} nodes, output '{}')", config.file, config.nodes.size(), config.output_node);

  TrajectoryWriter trajectory(options.output_dir, config.runner.pose_time_fraction);
  DiagnosticsWriter diagnostics(options.output_dir);
  Progress progress(options.progress);
  RunSummary summary;
  std::optional<VoxelMap> map;
  if (!options.map_path.empty()) map.emplace(options.map_voxel_m, options.map_max_points);

  // threads >= 2: decode, projection and the frontends' per-frame detection (prepare) of scan
  // k+1 overlap the rest of scan k (same results); run_pipelined sizes OpenCV's pool.
  Odometry& odometry = *odometry_ptr;
  uint64_t produced = 0;
  // With fixed-lag smoothing a pose is final one scan later: each is written when the next
  // scan's record arrives (revised if it says so), the last one at the end, or on an error.
  const bool hold_back = config.runner.fixed_lag_smoothing;
  std::optional<std::pair<double, Eigen::Matrix4d>> held;
  const auto write_held = [&] {
    if (held) trajectory.write(held->first, held->second);
    held.reset();
  };
  const std::function<std::optional<ProjectedScan>()> produce = [&]() -> std::optional<ProjectedScan> {
    if (options.max_scans != 0 && produced >= options.max_scans) return std::nullopt;
    std::optional<LidarScan> scan = source->next();
    if (!scan) return std::nullopt;
    ++produced;
    return odometry.prepare(std::make_shared<const LidarScan>(std::move(*scan)));
  };
  const std::function<void(ProjectedScan&&)> consume = [&](ProjectedScan&& projected) {
    const ScanRecord rec = odometry.finish(std::move(projected));
    summary.pipeline_ms_total += rec.step.times.total_ms;
    if (rec.status == "ok") ++summary.steps_ok;
    if (rec.status == "fallback") ++summary.fallbacks;
    if (!hold_back) {
      trajectory.write(rec.timestamp_s, rec.T_world_sensor);
    } else {
      if (held && rec.T_world_sensor_previous) held->second = *rec.T_world_sensor_previous;
      write_held();
      held.emplace(rec.timestamp_s, rec.T_world_sensor);
    }
    // (The map takes each scan at its pose as first estimated: smoothing moves it by millimetres.
    // The scan is deskewed to its scan time, the pose is at its pose time.)
    if (map) map->insert(*odometry.pipeline().last_scan(), rec.T_world_sensor * rec.step.T_scan_pose.inverse());
    diagnostics.write(rec.scan_index, rec.timestamp_s, rec.status, rec.step);
    ++summary.scans;
    progress.update(summary.scans, summary.fallbacks);
  };
  try {
    run_pipelined<ProjectedScan>(options.threads, produce, consume);
  } catch (...) {
    write_held();  // everything estimated so far is on disk
    throw;
  }
  write_held();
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
