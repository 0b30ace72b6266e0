#include "lvo/runner/trajectory_writers.hpp"

#include <cerrno>
#include <cstring>

#include <Eigen/Geometry>

#include "lvo/errors.hpp"

namespace lvo {

LineFile::LineFile(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw InputError(path + ": cannot create output file: " + std::strerror(errno));
}

LineFile::~LineFile() {
  if (file_) std::fclose(file_);
}

void LineFile::append(const std::string& line) {
  const std::string with_newline = line + "\n";
  if (std::fwrite(with_newline.data(), 1, with_newline.size(), file_) != with_newline.size() || std::fflush(file_) != 0)
    throw InputError(path_ + ": write failed: " + std::strerror(errno));
}

std::string tum_line(double timestamp_s, const Eigen::Matrix4d& T) {
  const Eigen::Quaterniond q(Eigen::Matrix3d(T.topLeftCorner<3, 3>()));
  const Eigen::Quaterniond qn = q.normalized();
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%.9f %.6f %.6f %.6f %.9f %.9f %.9f %.9f", timestamp_s, T(0, 3), T(1, 3), T(2, 3),
                qn.x(), qn.y(), qn.z(), qn.w());
  return buf;
}

std::string kitti_line(const Eigen::Matrix4d& T) {
  std::string out;
  char buf[32];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) {
      std::snprintf(buf, sizeof(buf), "%s%.9e", out.empty() ? "" : " ", T(r, c));
      out += buf;
    }
  return out;
}

TrajectoryWriter::TrajectoryWriter(const std::string& dir, double pose_time_fraction)
    : tum_(dir + "/trajectory.tum"), kitti_(dir + "/trajectory.kitti") {
  char buf[256];
  std::snprintf(buf, sizeof(buf),
                "# timestamp tx ty tz qx qy qz qw  (lidarvo: os_sensor pose in the first scan's frame, at each "
                "scan's pose time = column 0 + %.4f of its sweep)",
                pose_time_fraction);
  tum_.append(buf);
}

void TrajectoryWriter::write(double timestamp_s, const Eigen::Matrix4d& T_world_sensor) {
  if (!T_world_sensor.allFinite()) throw PluginError("refusing to write a non-finite pose to the trajectory");
  tum_.append(tum_line(timestamp_s, T_world_sensor));
  kitti_.append(kitti_line(T_world_sensor));
}

const char* DiagnosticsWriter::header() {
  return "scan,timestamp_s,status,features_prev,features_cur,matches,lifted,inliers,inlier_ratio,rmse_m,condition,"
         "step_translation_m,project_ms,deskew_ms,detect_ms,match_ms,lift_ms,reject_ms,solve_ms,total_ms,keyframe,message";
}

DiagnosticsWriter::DiagnosticsWriter(const std::string& dir) : file_(dir + "/diagnostics.csv") { file_.append(header()); }

void DiagnosticsWriter::write(uint64_t scan_index, double timestamp_s, const std::string& status, const StepResult& s) {
  std::string message = s.failure;
  for (char& c : message)
    if (c == '"' || c == '\n' || c == '\r') c = '\'';
  const double inlier_ratio = s.num_lifted > 0 ? static_cast<double>(s.num_inliers) / s.num_lifted : 0.0;
  char buf[512];
  std::snprintf(buf, sizeof(buf), "%llu,%.9f,%s,%zu,%zu,%zu,%zu,%zu,%.4f,%.6f,%.6f,%.6f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%llu,",
                static_cast<unsigned long long>(scan_index), timestamp_s, status.c_str(), s.num_features_prev,
                s.num_features_cur, s.num_matches, s.num_lifted, s.num_inliers, inlier_ratio, s.rmse_m, s.condition,
                s.T_prev_cur.topRightCorner<3, 1>().norm(), s.times.project_ms, s.times.deskew_ms, s.times.detect_ms,
                s.times.match_ms, s.times.lift_ms, s.times.reject_ms, s.times.solve_ms, s.times.total_ms,
                static_cast<unsigned long long>(s.keyframe_index));
  file_.append(std::string(buf) + "\"" + message + "\"");
}

}  // namespace lvo
