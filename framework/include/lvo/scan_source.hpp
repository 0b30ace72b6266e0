#pragma once
// A stream of LidarScans from a recording or a live sensor.
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "lvo/lidar_scan.hpp"

namespace lvo {

class ScanSource {
 public:
  virtual ~ScanSource() = default;
  /// Next complete scan, or nullopt at the end of the input. Throws InputError on bad data.
  virtual std::optional<LidarScan> next() = 0;
  /// The sensor the scans come from.
  virtual std::shared_ptr<const SensorInfo> sensor() const = 0;
  /// One line for logs, e.g. "pcap OS-1-128.pcap (RNG19_RFL8_SIG16_NIR16, 1024x128)".
  virtual std::string describe() const = 0;
};

/// Spherical projection used to organize unorganized clouds (KITTI/PCD/PLY) into an H x W range
/// image. Zero / NaN members mean "the format's default" (KITTI: HDL-64E, 64 rows, +2..-24.8 deg;
/// PCD/PLY: 128 rows, +22.5..-22.5 deg); 1024 columns, 10 Hz.
struct BeamModel {
  int rows = 0;
  int columns = 0;
  double fov_up_deg = std::numeric_limits<double>::quiet_NaN();    ///< elevation of the top row's centre
  double fov_down_deg = std::numeric_limits<double>::quiet_NaN();  ///< elevation of the bottom row's centre
  double frame_rate_hz = 0.0;       ///< used for timestamps when the folder has no times.txt
};

/// How incomplete frames are treated by sources that assemble scans from packets.
struct SourceOptions {
  std::string metadata_path;          ///< empty: <input stem>.json next to the input
  /// A frame missing more than this fraction of its column_window columns is dropped (with a
  /// warning); partially missing frames are kept with those columns invalid.
  double max_missing_column_fraction = 0.1;

  // Inputs beyond pcap (bags, folders, live sensor):
  std::string format;                ///< "" = detect from the file/scheme; pcap|bag|kitti|pcd|ply|udp
  std::string topic;                 ///< bag topic; "" = first PointCloud2, else first lidar PacketMsg topic
  std::string staggered = "auto";    ///< PointCloud2 columns: auto (detect), yes, no
  BeamModel beam_model;              ///< organizing unorganized clouds
  double live_idle_timeout_s = 0.0;  ///< udp://: end after this long without packets (0 = until Ctrl-C)
};

/// Opens any supported input by inspecting the path or scheme (or options.format). Throws InputError naming the
/// file and what was expected.
std::unique_ptr<ScanSource> open_scan_source(const std::string& input_path, const SourceOptions& options);

/// The metadata file open_scan_source uses when options.metadata_path is empty:
/// <input without extension>.json next to the input.
std::string default_metadata_path(const std::string& input_path);

/// Human-readable list of the input formats open_scan_source accepts (for --help and errors).
std::string supported_input_formats();

}  // namespace lvo
