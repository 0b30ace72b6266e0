#pragma once
// lvo::ScanSource over a folder of unorganized clouds, one file per scan in name order: KITTI
// velodyne *.bin, *.pcd or *.ply. Each is organized by the spherical beam model. Scan times come
// from times.txt (seconds, one line per scan; in the folder or its parent, as in KITTI
// sequences) when present, else index / frame rate.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lvo/scan_source.hpp"

namespace lvo::sources {

/// "kitti", "pcd" or "ply" by the files a folder (or its velodyne/ subfolder) holds; "" if none.
std::string detect_folder_format(const std::string& folder);

class FolderScanSource : public ScanSource {
 public:
  /// Throws InputError if the folder has no file of that format or times.txt is malformed.
  FolderScanSource(const std::string& folder, const std::string& format, const SourceOptions& options);
  std::optional<LidarScan> next() override;
  std::shared_ptr<const SensorInfo> sensor() const override { return sensor_; }
  std::string describe() const override;
  const std::vector<std::string>& files() const { return files_; }

 private:
  std::string folder_, format_;
  BeamModel model_;
  std::shared_ptr<const SensorInfo> sensor_;
  std::vector<std::string> files_;
  std::vector<double> times_s_;
  std::size_t next_ = 0;
};

std::unique_ptr<ScanSource> open_folder_source(const std::string& folder, const std::string& format,
                                               const SourceOptions& options);

}  // namespace lvo::sources
