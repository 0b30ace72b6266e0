#pragma once
// Output files of `lvo run`, written one line per scan and flushed at once, so an interrupted run
// leaves every finished scan on disk (and never a half-written line: each line is one write).
#include <cstdio>
#include <string>

#include <Eigen/Core>

#include "lvo/pipeline/pipeline.hpp"

namespace lvo {

/// An append-only text file; each append() is one fwrite + fflush of a complete line.
class LineFile {
 public:
  explicit LineFile(const std::string& path);
  ~LineFile();
  LineFile(const LineFile&) = delete;
  LineFile& operator=(const LineFile&) = delete;
  void append(const std::string& line);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

/// TUM line: "timestamp tx ty tz qx qy qz qw" (seconds, metres, Hamilton quaternion x y z w).
std::string tum_line(double timestamp_s, const Eigen::Matrix4d& T_world_sensor);
/// KITTI line: the first three rows of the 4x4 pose, row-major, 12 numbers.
std::string kitti_line(const Eigen::Matrix4d& T_world_sensor);

/// trajectory.tum + trajectory.kitti in one folder.
class TrajectoryWriter {
 public:
  /// pose_time_fraction (runner.pose_time_fraction) goes into the TUM header: when the poses hold.
  TrajectoryWriter(const std::string& output_dir, double pose_time_fraction);
  void write(double timestamp_s, const Eigen::Matrix4d& T_world_sensor);

 private:
  LineFile tum_, kitti_;
};

/// Per-scan diagnostics.csv: status, counts, quality and per-stage timing.
class DiagnosticsWriter {
 public:
  explicit DiagnosticsWriter(const std::string& output_dir);
  /// status: "first", "ok" or "fallback"; `failure` is the reason for a fallback.
  void write(uint64_t scan_index, double timestamp_s, const std::string& status, const StepResult& step);
  static const char* header();

 private:
  LineFile file_;
};

}  // namespace lvo
