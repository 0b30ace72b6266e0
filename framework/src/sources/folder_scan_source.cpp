#include "lvo/sources/folder_scan_source.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lvo/errors.hpp"
#include "lvo/sources/point_files.hpp"
#include "lvo/sources/spherical_organizer.hpp"

namespace lvo::sources {

namespace fs = std::filesystem;

namespace {

const char* extension_of(const std::string& format) {
  return format == "kitti" ? ".bin" : format == "pcd" ? ".pcd" : ".ply";
}

std::vector<std::string> files_with(const fs::path& dir, const std::string& ext) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && e.path().extension() == ext) out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

/// KITTI sequences keep the scans in velodyne/ next to times.txt.
fs::path scan_dir(const std::string& folder, const std::string& ext) {
  if (files_with(folder, ext).empty() && fs::is_directory(fs::path(folder) / "velodyne")) return fs::path(folder) / "velodyne";
  return folder;
}

std::vector<double> read_times(const fs::path& dir) {
  for (const fs::path& p : {dir / "times.txt", dir.parent_path() / "times.txt"}) {
    std::error_code ec;
    if (!fs::exists(p, ec)) continue;
    std::ifstream in(p);
    std::vector<double> t;
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      std::istringstream ls(line);
      double v;
      if (!(ls >> v) || !std::isfinite(v))
        throw InputError(p.string() + ": line " + std::to_string(n) + ": expected a time in seconds, got '" + line + "'");
      t.push_back(v);
    }
    spdlog::info("{}: {} scan times", p.string(), t.size());
    return t;
  }
  return {};
}

}  // namespace

std::string detect_folder_format(const std::string& folder) {
  for (const char* f : {"kitti", "pcd", "ply"})
    if (!files_with(scan_dir(folder, extension_of(f)), extension_of(f)).empty()) return f;
  return "";
}

FolderScanSource::FolderScanSource(const std::string& folder, const std::string& format, const SourceOptions& options)
    : folder_(folder), format_(format), model_(resolve_beam_model(options.beam_model, format)) {
  const fs::path dir = scan_dir(folder, extension_of(format));
  files_ = files_with(dir, extension_of(format));
  if (files_.empty())
    throw InputError(folder + ": no " + std::string(extension_of(format)) + " files (expected a " + format + " folder)");
  times_s_ = read_times(dir);
  if (!times_s_.empty() && times_s_.size() != files_.size())
    spdlog::warn("{}: times.txt has {} lines for {} scans; scans without a line use index / {} Hz", folder,
                 times_s_.size(), files_.size(), model_.frame_rate_hz);
  sensor_ = std::make_shared<const SensorInfo>(beam_model_sensor(model_, folder));
}

std::string FolderScanSource::describe() const {
  return format_ + " folder " + folder_ + " (" + std::to_string(files_.size()) + " scans, organized " +
         std::to_string(model_.rows) + "x" + std::to_string(model_.columns) + ")";
}

std::optional<LidarScan> FolderScanSource::next() {
  if (next_ >= files_.size()) return std::nullopt;
  const std::size_t i = next_++;
  const std::string& file = files_[i];
  PointSet pts;
  try {
    pts = format_ == "kitti" ? read_kitti_bin(file) : format_ == "pcd" ? read_pcd(file) : read_ply(file);
  } catch (const std::logic_error& e) {  // std::stoul and friends on a malformed header
    throw InputError(file + ": malformed header (" + e.what() + ")");
  }
  const double t_s = i < times_s_.size() ? times_s_[i] : static_cast<double>(i) / model_.frame_rate_hz;
  OrganizeStats st;
  LidarScan scan = organize_points(pts, model_, sensor_, std::llround(t_s * 1e9), i, &st);
  spdlog::debug("{}: {} points -> {} pixels ({} outside the beam model's FOV, {} hidden behind nearer points)",
                fs::path(file).filename().string(), st.points, st.placed, st.outside_fov, st.occluded);
  if (i == 0 && st.points > 0 && st.outside_fov * 4 > st.points)
    spdlog::warn("{}: {} of {} points fall outside the beam model's {:+.1f}..{:+.1f} deg; set --beam-fov-up/--beam-fov-down",
                 file, st.outside_fov, st.points, model_.fov_up_deg, model_.fov_down_deg);
  return scan;
}

std::unique_ptr<ScanSource> open_folder_source(const std::string& folder, const std::string& format,
                                               const SourceOptions& options) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw InputError(folder + ": --format " + format + " needs a folder of scans");
  return std::make_unique<FolderScanSource>(folder, format, options);
}

}  // namespace lvo::sources
