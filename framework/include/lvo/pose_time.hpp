#pragma once
// A scan's pose time: the instant lidarvo reports the sensor's pose for a scan at (trajectory.tum,
// the simulator's gt.tum), a fixed fraction into the sweep rather than the scan time (column 0).
//
// Why: the columns of two consecutive scans are fired at the same times into their sweeps, so
// what a continuous-time registration sees is how the two sweeps' poses differ at each firing
// time, and it fits that difference with a line (a step and a rate). The motion changes within a
// sweep (a hand-held sensor's pitch swings at ~2 Hz, a turn ends), so the difference is a curve.
// With its information spread over the sweep, the least-squares line through a quadratic misses
// it by D^2/6 of the curvature at the sweep's start, the most anywhere, and crosses it at the two
// Gauss-Legendre nodes D (1/2 -+ 1/(2 sqrt 3)). The pose at the first node is what the fit
// determines best; the second is as exact for the curvature, but the measured translation error
// grows through the sweep (docs/ACCURACY.md problem 16).
#include <cstdint>

#include "lvo/lidar_scan.hpp"

namespace lvo {

/// Pose time = first column time + this fraction of the sweep (the first Gauss-Legendre node).
inline constexpr double kPoseTimeSweepFraction = 0.21132486540518713;  // (1 - 1/sqrt(3)) / 2

/// Pose time of a sweep whose columns were fired from first_column_ns to last_column_ns, at
/// `fraction` of it (runner.pose_time_fraction; 0 = the scan time).
int64_t pose_time_ns(int64_t first_column_ns, int64_t last_column_ns, double fraction = kPoseTimeSweepFraction);

/// The scan's pose time: from its column-0 time to its latest column time. A scan without
/// per-column times spanning a sweep (nothing to place the pose in) has its scan time.
int64_t pose_time_ns(const LidarScan& scan, double fraction = kPoseTimeSweepFraction);

}  // namespace lvo
