#pragma once
// `lvo run`: input -> pipeline -> trajectory.tum/.kitti + diagnostics.csv, flushed per scan.
#include <cstdint>
#include <functional>
#include <string>

#include "lvo/graph/pipeline_config.hpp"
#include "lvo/scan_source.hpp"

namespace lvo {

struct RunOptions {
  std::string input_path;
  std::string output_dir;
  SourceOptions source;
  uint64_t max_scans = 0;      ///< 0 = all
  bool progress = false;       ///< draw a progress line on stderr
  std::string map_path;        ///< non-empty: accumulate a voxel map and write it there (binary PLY)
  double map_voxel_m = 0.1;    ///< initial voxel edge of the map
  size_t map_max_points = 2'000'000;  ///< memory bound: the map coarsens to stay below this
  /// 1: everything on one core (OpenCV too). 2: decode, projection and the frontends' prepare()
  /// (detection) of scan k+1 overlap the rest of scan k on a second thread; OpenCV gets a pool of 1 or 2,
  /// chosen from the first scans' stage times. Results are identical either way.
  int threads = 1;
};

struct RunSummary {
  uint64_t scans = 0;
  uint64_t steps_ok = 0;
  uint64_t fallbacks = 0;
  double wall_s = 0;           ///< whole run including decode
  double pipeline_ms_total = 0;  ///< sum of per-scan pipeline time (after decode)
};

/// Runs the pipeline on every scan of the input. Throws ConfigError / InputError / PluginError.
RunSummary run_odometry(const PipelineConfig& config, const RunOptions& options);

}  // namespace lvo
