#pragma once
// The simulated Ouster: for scan k and measurement id m it fires every beam at the column's own
// time t_m = k / fps + m / (fps W) from the trajectory's pose at t_m (so scans are distorted by
// the motion exactly as real ones), ray casts each beam from its beam origin along the
// direction the metadata's XYZ look-up table gives, and turns what it meets into the staggered
// packet fields of the sensor's profile. The reader destaggers and computes XYZ later.
#include <cstdint>
#include <memory>
#include <vector>

#include "lvo/ouster/packet_format.hpp"
#include "lvo/ouster/raw_frame.hpp"
#include "lvo/ouster/xyz_lut.hpp"
#include "lvo/pose_time.hpp"
#include "lvo/sensor_info.hpp"
#include "lvo/sim/primitives.hpp"
#include "lvo/sim/radiometry.hpp"
#include "lvo/sim/scene.hpp"
#include "lvo/sim/trajectory.hpp"

namespace lvo::sim {

struct SensorModelOptions {
  RadiometryParams radiometry;
  /// false: an ideal sensor (expected photon counts, no range noise, no dark counts); values are
  /// still quantised to the profile.
  bool noise = true;
  /// Per-beam dark counts of the near-IR channel are drawn in [0, this) (the stripes the SDK's
  /// BeamUniformityCorrector removes).
  double nir_dark_count_max_photons = 40.0;
  /// true (a real spinning sensor): each column is fired from the pose at its own time, so a
  /// moving sensor's scans are distorted. false: every column of scan k from the pose at its
  /// column-0 time (an idealised, undistorted sensor; timestamps are unchanged).
  bool motion_during_sweep = true;
  /// When in each sweep the ground truth holds the pose (fraction of the sweep after column 0):
  /// lvo run's runner.pose_time_fraction, so that the two pair by timestamp.
  double pose_time_fraction = kPoseTimeSweepFraction;
  /// Rays per pixel for the passive near-IR: a real pixel integrates the light over its field of
  /// view, so edges, shadows and fine texture average out instead of aliasing into patterns that
  /// stick to the pixel grid (which biases image trackers towards zero motion). The first ray
  /// is the laser beam's; the others are jittered over the pixel. 1 = point sampling.
  int ambient_rays = 3;
  /// Handheld trajectories: model the operator's body behind/below the sensor.
  bool operator_body = true;
  int threads = 2;
  /// Sensor clock at the first column of the first scan (TIME_FROM_INTERNAL_OSC: since boot).
  uint64_t start_timestamp_ns = 100'000'000'000ull;
  double trace_limit_m = 300.0;  ///< rays are cast this far (ambient of far surfaces)
};

/// Ground truth of one simulated frame, staggered like the RawFrame (row-major H x W).
struct FrameTruth {
  std::vector<float> range_m;     ///< noise-free range the sensor would report; 0 = nothing hit
  std::vector<uint8_t> operator_hit;  ///< 1 = the beam met the operator's body
};

class SensorModel {
 public:
  /// scene and trajectory must outlive the model. Throws InputError when the sensor's profile
  /// has no packet layout.
  SensorModel(std::shared_ptr<const SensorInfo> sensor, const Scene& scene, const Trajectory& trajectory,
              const SensorModelOptions& options, uint64_t seed);

  /// Scan k as the sensor's packets carry it (staggered, quantised to the profile, invalid
  /// columns outside column_window zeroed). Deterministic in (seed, k), whatever the threads.
  ouster::RawFrame simulate_frame(uint64_t k, FrameTruth* truth = nullptr) const;

  /// Sensor-clock timestamp of measurement id m of scan k, ns.
  uint64_t column_timestamp_ns(uint64_t k, int m) const;
  /// Trajectory time of a sensor-clock timestamp, seconds.
  double trajectory_time_s(uint64_t timestamp_ns) const;
  /// The pose of the os_sensor frame at that timestamp.
  Eigen::Isometry3d T_world_sensor(uint64_t timestamp_ns) const;

  const SensorInfo& sensor() const { return *sensor_; }
  const ouster::PacketFormat& format() const { return format_; }
  const SensorModelOptions& options() const { return options_; }

 private:
  struct BeamResult {
    PixelMeasurement pixel;
    float true_range_m = 0;    ///< noise-free range of what the beam met (0: nothing)
    bool on_operator = false;  ///< it met the operator's body
  };
  void simulate_columns(uint64_t k, int m_begin, int m_end, ouster::RawFrame& frame, FrameTruth* truth) const;
  /// Beam i of column m of scan k fired from T_ws: ray cast, shading, the pixel's fields.
  BeamResult measure_beam(uint64_t k, int m, int i, const Eigen::Isometry3d& T_ws, RayScratch& scratch) const;
  /// Near-IR photons along a ray from the sensor: the surface it meets, or the sky.
  double ambient_along(const Ray& ray, RayScratch& scratch) const;
  /// Mean near-IR over the pixel: `first` (the beam's own) plus ambient_rays - 1 rays jittered
  /// within the pixel around `beam`.
  double pixel_ambient(double first, const Ray& beam, const Eigen::Vector3d& up, uint64_t key, RayScratch& scratch) const;

  std::shared_ptr<const SensorInfo> sensor_;
  const Scene& scene_;
  const Trajectory& trajectory_;
  SensorModelOptions options_;
  uint64_t seed_;
  ouster::PacketFormat format_;
  // Per staggered pixel (i * W + m), in os_sensor: beam origin (metres) and unit direction.
  std::vector<Eigen::Vector3d> origin_sensor_m_, direction_sensor_;
  double pixel_angle_rad_ = 0;               ///< angular size of a pixel (footprint of textures)
  double column_angle_rad_ = 0, beam_spacing_rad_ = 0;
  double beam_offset_m_ = 0;                 ///< added to the beam-origin distance in the range (LUT's n)
  std::vector<double> dark_count_photons_;   ///< per beam
  std::vector<Primitive> operator_body_;     ///< in the os_sensor frame
};

}  // namespace lvo::sim
