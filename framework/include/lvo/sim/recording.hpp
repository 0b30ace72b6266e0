#pragma once
// `lvo sim` as a library call: scene + trajectory + sensor model -> a recording folder
//   scan.pcap   Ouster lidar UDP packets (IPv4-fragmented, Ethernet, classic pcap)
//   scan.json   the sensor's metadata (nested v3 dialect)
//   gt.tum      exact pose of os_sensor in the first scan's frame at each scan's pose time
//               (lvo/pose_time.hpp; seconds of the sensor clock): the convention `lvo run` writes
//   gt.kitti    the same poses, 3x4 row-major
//   sim.json    how it was made; written last, so its presence means the folder is complete
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "lvo/sensor_info.hpp"
#include "lvo/sim/scene_builders.hpp"
#include "lvo/sim/sensor_model.hpp"
#include "lvo/sim/trajectory.hpp"

namespace lvo::sim {

struct SimOptions {
  SceneKind scene = SceneKind::Urban;
  TrajectoryKind trajectory = TrajectoryKind::Walk;
  uint64_t scans = 100;
  std::optional<UdpProfile> profile;  ///< default: the metadata's (nominal sensor: RNG19_RFL8_SIG16_NIR16)
  std::string metadata_path;          ///< empty: the nominal OS-1-128
  uint64_t seed = 1;
  std::string output_dir;
  SensorModelOptions sensor;
};

struct RecordingFiles {
  std::string pcap, json, gt_tum, gt_kitti, manifest;
};
RecordingFiles recording_files(const std::string& dir);

struct SimSummary {
  RecordingFiles files;
  SensorInfo sensor;
  uint64_t scans = 0;
  uint64_t packets = 0;
  double return_fraction = 0;     ///< pixels with a range / all pixels
  double path_length_m = 0;       ///< of the GT
  double duration_s = 0;          ///< scans / frame rate
  double seconds_scene = 0;       ///< building the scene
  double seconds_sensor = 0;      ///< ray casting and the sensor model
  double seconds_total = 0;       ///< everything, including encoding and writing
};

/// The sensor a recording uses: options.metadata_path parsed (or the nominal OS-1-128), with
/// options.profile applied. Throws InputError for unreadable metadata or a layout the packets
/// cannot have (W not a multiple of columns_per_packet, packet > 64 KiB).
SensorInfo recording_sensor(const SimOptions& options);

/// One canonical line naming everything that determines the recording's content.
std::string recording_parameters(const SimOptions& options);
/// True when `dir` holds a complete recording made with exactly these parameters.
bool recording_is_complete(const std::string& dir, const SimOptions& options);

using SimProgress = std::function<void(uint64_t done, uint64_t total)>;

/// Simulates and writes the recording into options.output_dir (created). Files are written
/// under temporary names and renamed at the end, sim.json last. progress(done, total) is
/// called after every scan.
SimSummary write_recording(const SimOptions& options, const SimProgress& progress = {});

/// The writing half of write_recording, for any scene and trajectory (tests build their own):
/// scans 0..scans-1 of `model` into `dir`. `parameters` is recorded in sim.json and the
/// metadata's user_data. Fills every SimSummary field but seconds_scene.
SimSummary write_simulated_recording(const SensorModel& model, uint64_t scans, const std::string& dir,
                                     const std::string& parameters, const SimProgress& progress = {});

}  // namespace lvo::sim
