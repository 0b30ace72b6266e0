// The benchmark loop: Odometry (the runner's per-scan logic) over preloaded or streamed scans,
// 1 or 2 threads, with the per-stage figures taken from each scan's StepResult.times.
#include <algorithm>
#include <chrono>
#include <fstream>
#include <optional>
#include <sstream>
#include <cmath>
#include <utility>

#include <Eigen/Geometry>

#include <spdlog/spdlog.h>

#include "bench/process_stats.hpp"
#include "lvo/bench/bench.hpp"
#include "lvo/errors.hpp"
#include "lvo/runner/odometry.hpp"
#include "runner/pipelined_run.hpp"

namespace lvo::bench {

namespace {

using Clock = std::chrono::steady_clock;

std::vector<Eigen::Matrix4d> read_kitti_poses(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the reference poses");
  std::vector<Eigen::Matrix4d> poses;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) ss >> T(r, c);
    if (!ss) throw InputError(path + ": expected 12 numbers per line (KITTI poses)");
    poses.push_back(T);
  }
  return poses;
}

double angle_deg(const Eigen::Matrix3d& R) { return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / M_PI; }

struct Samples {
  std::vector<double> decode, project, detect, match, lift, reject, solve, total;
  void add(const StageTimes& t) {
    project.push_back(t.project_ms);
    detect.push_back(t.detect_ms);
    match.push_back(t.match_ms);
    lift.push_back(t.lift_ms);
    reject.push_back(t.reject_ms);
    solve.push_back(t.solve_ms);
    total.push_back(t.total_ms);
  }
};

}  // namespace

BenchResult run_bench(const PipelineConfig& config, const BenchOptions& o) {
  if (o.threads < 1 || o.threads > 2) throw InputError("bench: --threads must be 1 or 2");
  if (o.repeat < 1) throw InputError("bench: --repeat must be >= 1");
  // OpenCV's pool (shared by the plugins, which load the same libopencv_core) is sized by
  // run_pipelined as in `lvo run`: 1 with one thread (single-thread figures are one core), 1 or 2
  // with two, by which stage is longer. Results do not depend on it.

  BenchResult r;
  r.config = config.file;
  r.input = o.input_path;
  r.mode = o.stream ? "stream" : "preloaded";
  r.machine = machine_description();
  r.threads = o.threads;
  r.repeat = o.repeat;
  r.loadavg_start = loadavg_1min();

  Samples samples;
  std::vector<std::shared_ptr<const LidarScan>> scans;
  if (!o.stream) {
    PreloadedInput in = preload(o.input_path, o.source, o.max_scans);
    spdlog::info("input: {} ({} scans preloaded)", in.describe, in.scans.size());
    samples.decode = in.decode_ms;
    scans = std::move(in.scans);
    if (o.synthetic_yaw_px != 0 && scans.size() == 1) {
      spdlog::info("single-scan input: {} scans rotated by {} columns per step (exact yaw)", o.synthetic_scans,
                   o.synthetic_yaw_px);
      scans = make_yaw_sequence(*scans.front(), o.synthetic_yaw_px, o.synthetic_scans);
    }
    for (const auto& s : scans) r.input_mb += static_cast<double>(scan_bytes(*s)) / (1024.0 * 1024.0);
  } else if (o.synthetic_yaw_px != 0) {
    throw InputError("bench: the synthetic yaw sequence needs preloaded scans (drop --stream)");
  }

  // The synthetic sequence's exact step: p_prev = Rz(2 pi k / W) p_cur, no translation.
  std::optional<Eigen::Matrix3d> exact_R;
  if (!o.stream && o.synthetic_yaw_px != 0 && !scans.empty() && scans.size() > 1 && scans[0]->width > 0)
    exact_R = Eigen::AngleAxisd(2.0 * M_PI * o.synthetic_yaw_px / scans[0]->width, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<double> rot_err_deg, trans_err_m;
  const std::vector<Eigen::Matrix4d> gt = o.gt_kitti_path.empty() ? std::vector<Eigen::Matrix4d>{} : read_kitti_poses(o.gt_kitti_path);

  Odometry odometry(config);
  const double cpu0 = cpu_seconds();
  const auto t0 = Clock::now();
  // CPU time of each stage on its own thread: how balanced the two pipeline stages are, a
  // figure the machine's load hardly changes (wall-clock speedups it does).
  double produce_cpu_s = 0, consume_cpu_s = 0;
  auto add_cpu = [&](const StageCpu& c) {
    produce_cpu_s += c.produce_s;
    consume_cpu_s += c.consume_s;
    r.opencv_threads = c.opencv_threads;
  };
  // Rotation [deg] and translation [m] error of the step that ends at scan `index`, if known.
  const auto step_error = [&](uint64_t index, const Eigen::Matrix4d& T) -> std::optional<std::pair<double, double>> {
    if (exact_R) return std::make_pair(angle_deg(exact_R->transpose() * T.topLeftCorner<3, 3>()), T.topRightCorner<3, 1>().norm());
    if (index < 1 || index >= gt.size()) return std::nullopt;
    const Eigen::Matrix4d E = (gt[index - 1].inverse() * gt[index]).inverse() * T;
    return std::make_pair(angle_deg(E.topLeftCorner<3, 3>()), E.topRightCorner<3, 1>().norm());
  };
  std::optional<uint64_t> last_error_index;  // the scan the last recorded error is of
  const std::function<void(ProjectedScan&&)> consume = [&](ProjectedScan&& projected) {
    const ScanRecord rec = odometry.finish(std::move(projected));
    ++r.scans;
    if (rec.status == "fallback") ++r.fallbacks;
    if (!rec.step.has_step) return;
    ++r.steps;
    samples.add(rec.step.times);
    // runner.fixed_lag_smoothing: the previous step as finally written replaces its first estimate.
    if (rec.step.T_prev_cur_at_pose_time_previous_smoothed && last_error_index && *last_error_index + 1 == rec.scan_index)
      if (const auto e = step_error(*last_error_index, *rec.step.T_prev_cur_at_pose_time_previous_smoothed)) {
        rot_err_deg.back() = e->first;
        trans_err_m.back() = e->second;
      }
    last_error_index.reset();
    if (const auto e = step_error(rec.scan_index, rec.step.T_prev_cur_at_pose_time)) {  // the GT is at pose times
      rot_err_deg.push_back(e->first);
      trans_err_m.push_back(e->second);
      last_error_index = rec.scan_index;
    }
  };
  for (int pass = 0; pass < o.repeat; ++pass) {
    odometry.reset();  // each pass is its own sequence: the last -> first step is not a motion
    if (o.stream) {
      auto source = open_scan_source(o.input_path, o.source);
      if (pass == 0) spdlog::info("input: {} (streamed)", source->describe());
      uint64_t n = 0;
      add_cpu(run_pipelined<ProjectedScan>(o.threads, [&]() -> std::optional<ProjectedScan> {
        if (o.max_scans != 0 && n >= o.max_scans) return std::nullopt;
        const auto td = Clock::now();
        std::optional<LidarScan> scan = source->next();
        if (!scan) return std::nullopt;
        ++n;
        samples.decode.push_back(std::chrono::duration<double, std::milli>(Clock::now() - td).count());
        return odometry.prepare(std::make_shared<const LidarScan>(std::move(*scan)));
      }, consume));
    } else {
      size_t next = 0;
      add_cpu(run_pipelined<ProjectedScan>(o.threads, [&]() -> std::optional<ProjectedScan> {
        if (next >= scans.size()) return std::nullopt;
        return odometry.prepare(scans[next++]);
      }, consume));
    }
    if (pass == 0) r.rss_after_first_pass_mb = rss_mb();
    const int done = pass + 1;
    if (done == 1 || done == std::max(1, o.repeat / 10) || done == std::max(1, o.repeat / 2) || done == o.repeat)
      if (r.rss_by_pass_mb.empty() || r.rss_by_pass_mb.back().first != done) r.rss_by_pass_mb.emplace_back(done, rss_mb());
  }
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  r.cpu_s = cpu_seconds() - cpu0;
  if (r.scans == 0) throw InputError(o.input_path + ": no complete scan in the input");
  {
    const double n = static_cast<double>(r.scans), p = 1e3 * produce_cpu_s / n, c = 1e3 * consume_cpu_s / n;
    const double others = std::max(0.0, 1e3 * r.cpu_s / n - p - c);
    spdlog::info("CPU ms per scan: produce {:.3f} (decode/project/prepare), consume {:.3f} (the rest), other threads {:.3f}; "
                 "two stages at most {:.2f}x one",
                 p, c, others, (p + c + others) / std::max({p, c, 1e-9}));
  }
  r.scans_per_s = r.wall_s > 0 ? static_cast<double>(r.scans) / r.wall_s : 0.0;
  r.rss_end_mb = rss_mb();
  r.peak_rss_mb = peak_rss_mb();
  r.loadavg_end = loadavg_1min();
  if (!rot_err_deg.empty()) {
    r.has_step_errors = true;
    // stat_of works on any unit; the field names say which.
    r.step_rotation_error_deg_median = stat_of(rot_err_deg).median_ms;
    r.step_rotation_error_deg_max = *std::max_element(rot_err_deg.begin(), rot_err_deg.end());
    r.step_translation_error_m_median = stat_of(trans_err_m).median_ms;
    r.step_translation_error_m_max = *std::max_element(trans_err_m.begin(), trans_err_m.end());
  }
  r.stages = {{"decode", stat_of(samples.decode)}, {"project", stat_of(samples.project)},
              {"detect", stat_of(samples.detect)}, {"match", stat_of(samples.match)},
              {"lift", stat_of(samples.lift)},     {"reject", stat_of(samples.reject)},
              {"solve", stat_of(samples.solve)},   {"total", stat_of(samples.total)}};
  return r;
}

}  // namespace lvo::bench
