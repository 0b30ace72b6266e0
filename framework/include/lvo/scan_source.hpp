#pragma once
// A stream of LidarScans from a recording or a live sensor.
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

/// How incomplete frames are treated by sources that assemble scans from packets.
struct SourceOptions {
  std::string metadata_path;          ///< empty: <input stem>.json next to the input
  /// A frame missing more than this fraction of its column_window columns is dropped (with a
  /// warning); partially missing frames are kept with those columns invalid.
  double max_missing_column_fraction = 0.1;
};

/// Opens any supported input by inspecting the path (pcap today). Throws InputError naming the
/// file and what was expected.
std::unique_ptr<ScanSource> open_scan_source(const std::string& input_path, const SourceOptions& options);

/// The metadata file open_scan_source uses when options.metadata_path is empty:
/// <input without extension>.json next to the input.
std::string default_metadata_path(const std::string& input_path);

/// Human-readable list of the input formats open_scan_source accepts (for --help and errors).
std::string supported_input_formats();

}  // namespace lvo
