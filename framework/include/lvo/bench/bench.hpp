#pragma once
// `lvo bench`: the pipeline on an input, timed per stage with the runner's own per-scan timing
// (the diagnostics.csv columns), plus decode, throughput, CPU time and memory.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "lvo/graph/pipeline_config.hpp"
#include "lvo/lidar_scan.hpp"
#include "lvo/scan_source.hpp"

namespace lvo::bench {

struct BenchOptions {
  std::string input_path;
  SourceOptions source;
  int repeat = 1;            ///< passes over the input; the pipeline is reset() between passes
  int threads = 1;           ///< 1, or 2 = pipelined (decode/project of scan k+1 overlaps scan k)
  uint64_t max_scans = 0;    ///< per pass, 0 = all
  /// false: scans are decoded once up front and kept in memory, so disk and decode are not in
  /// the pipeline figures (decode has its own). true: every pass decodes from the input as
  /// `lvo run` does (decode is then part of the wall time; peak RSS is that of a real run).
  bool stream = false;
  /// > 0 and the input has a single scan: a sequence of synthetic_scans scans made by rotating
  /// it synthetic_yaw_px columns per step (an exact yaw; see make_yaw_sequence).
  int synthetic_yaw_px = 0;
  int synthetic_scans = 50;
  /// Optional reference poses (KITTI: 12 numbers per line, one line per scan of the input, the
  /// os_sensor pose as `lvo run` writes it, e.g. `lvo sim`'s gt.kitti): step errors are reported.
  std::string gt_kitti_path;
};

/// Median, 95th percentile (nearest rank) and mean of one per-scan figure, milliseconds.
struct Stat {
  double median_ms = 0, p95_ms = 0, mean_ms = 0;
  size_t count = 0;
};
Stat stat_of(std::vector<double> samples_ms);

struct BenchResult {
  std::string config, input, mode, machine;
  int threads = 1, repeat = 1, opencv_threads = 0;
  uint64_t scans = 0;      ///< processed, all passes
  uint64_t steps = 0;      ///< scans with a previous scan (the stage figures are over these)
  uint64_t fallbacks = 0;
  std::map<std::string, Stat> stages;  ///< decode, project, detect, match, lift, reject, solve, total
  double wall_s = 0;       ///< the processing loop (preloaded: no decode; stream: with decode)
  double cpu_s = 0;        ///< process CPU time of the loop (user + system, all threads)
  double scans_per_s = 0;  ///< scans / wall_s
  double peak_rss_mb = 0;  ///< VmHWM of the process
  double input_mb = 0;     ///< memory held by preloaded scans (0 when streaming)
  double rss_after_first_pass_mb = 0, rss_end_mb = 0;  ///< flat = no growth with run length
  std::vector<std::pair<int, double>> rss_by_pass_mb;   ///< (pass, RSS after it) at 1, 10 %, 50 %, 100 % of the passes
  double loadavg_start = 0, loadavg_end = 0;  ///< 1-minute load: > cores means a busy machine
  /// Synthetic yaw sequence or --gt: per-step error against the exact motion (median, max).
  bool has_step_errors = false;
  double step_rotation_error_deg_median = 0, step_rotation_error_deg_max = 0;
  double step_translation_error_m_median = 0, step_translation_error_m_max = 0;
};

/// Runs the benchmark. Throws ConfigError / InputError / PluginError like `lvo run`.
BenchResult run_bench(const PipelineConfig& config, const BenchOptions& options);

/// The JSON document of `lvo bench -o` (keys in bench_json's comment / README).
std::string bench_json(const BenchResult& r);
/// The human-readable table `lvo bench` prints.
std::string bench_text(const BenchResult& r);

/// Scans of a pcap decoded up front; decode_ms has one packet decode + destagger + XYZ time per
/// decoded scan (reading the file is not in it), from extra decode passes that do not keep
/// their scans (buffers reused as in a run), at least 30 samples.
struct PreloadedInput {
  std::vector<std::shared_ptr<const LidarScan>> scans;
  std::vector<double> decode_ms;
  std::string describe;
};
PreloadedInput preload(const std::string& input_path, const SourceOptions& source, uint64_t max_scans);

/// `count` scans: `scan` rotated by k * yaw_px columns for k = 0 .. count-1 (a circular column
/// shift of every channel and the matching rotation of xyz about z; timestamps advance one
/// frame period per step). The exact-yaw construction of tests/method.
std::vector<std::shared_ptr<const LidarScan>> make_yaw_sequence(const LidarScan& scan, int yaw_px, int count);

/// Bytes held by a scan's arrays.
size_t scan_bytes(const LidarScan& scan);

}  // namespace lvo::bench
