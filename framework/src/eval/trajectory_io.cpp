#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "lvo/errors.hpp"
#include "lvo/eval/trajectory.hpp"

namespace lvo::eval {

namespace {

constexpr size_t kTumColumns = 8;
constexpr size_t kKittiColumns = 12;
// Writers print 6-9 decimals; anything further from unit norm / orthonormality is not a pose.
constexpr double kQuaternionNormTolerance = 1e-3;
constexpr double kOrthonormalityTolerance = 1e-3;

std::string where(const std::string& path, size_t line_number) { return path + ":" + std::to_string(line_number) + ": "; }

/// A data row: its 1-based line number and its whitespace-separated fields.
struct Row {
  size_t line_number = 0;
  std::vector<std::string> fields;
};

std::vector<std::string> split_whitespace(const std::string& line) {
  std::vector<std::string> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

/// Every non-empty, non-comment line. Throws InputError when the file cannot be opened.
std::vector<Row> read_rows(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open trajectory file: " + std::strerror(errno));
  std::vector<Row> rows;
  size_t line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    Row row{line_number, split_whitespace(line)};
    if (row.fields.empty() || row.fields.front().front() == '#') continue;
    rows.push_back(std::move(row));
  }
  if (rows.empty()) throw InputError(path + ": no poses (the file is empty or only has comments)");
  return rows;
}

/// from_chars, not strtod: independent of the C locale.
std::vector<double> parse_numbers(const Row& row, const std::string& path) {
  std::vector<double> values;
  for (size_t c = 0; c < row.fields.size(); ++c) {
    const std::string& f = row.fields[c];
    const char* begin = f.data() + (f.front() == '+' ? 1 : 0);
    double v = 0;
    const auto [end, ec] = std::from_chars(begin, f.data() + f.size(), v);
    if (ec != std::errc() || end != f.data() + f.size())
      throw InputError(where(path, row.line_number) + "column " + std::to_string(c + 1) + ": '" + f + "' is not a number");
    if (!std::isfinite(v))
      throw InputError(where(path, row.line_number) + "column " + std::to_string(c + 1) + ": non-finite value '" + f + "'");
    values.push_back(v);
  }
  return values;
}

TrajectoryFormat format_from_columns(const Row& row, const std::string& path) {
  if (row.fields.size() == kTumColumns) return TrajectoryFormat::Tum;
  if (row.fields.size() == kKittiColumns) return TrajectoryFormat::Kitti;
  throw InputError(where(path, row.line_number) + "cannot tell the trajectory format from " +
                   std::to_string(row.fields.size()) +
                   " columns (TUM rows have 8: timestamp tx ty tz qx qy qz qw; KITTI rows have 12: a 3x4 row-major "
                   "matrix); pass --format if the file is one of them");
}

void require_columns(const Row& row, const std::string& path, TrajectoryFormat format) {
  const size_t expected = format == TrajectoryFormat::Tum ? kTumColumns : kKittiColumns;
  if (row.fields.size() == expected) return;
  const char* layout = format == TrajectoryFormat::Tum ? "TUM rows are 'timestamp tx ty tz qx qy qz qw'"
                                                       : "KITTI rows are 12 numbers, a 3x4 row-major matrix";
  throw InputError(where(path, row.line_number) + "expected " + std::to_string(expected) + " numbers, found " +
                   std::to_string(row.fields.size()) + " (" + layout + ")");
}

/// TUM: q is Hamilton, x y z w order, body -> world.
Eigen::Matrix4d tum_pose(const std::vector<double>& v, const Row& row, const std::string& path) {
  Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
  const double norm = q.norm();
  if (std::abs(norm - 1.0) > kQuaternionNormTolerance)
    throw InputError(where(path, row.line_number) + "quaternion (qx qy qz qw) has norm " + std::to_string(norm) +
                     ", expected 1");
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = q.normalized().toRotationMatrix();
  T.topRightCorner<3, 1>() = Eigen::Vector3d(v[1], v[2], v[3]);
  return T;
}

/// KITTI: rows of [R | t]; R must be a rotation up to print precision, then projected onto SO(3).
Eigen::Matrix4d kitti_pose(const std::vector<double>& v, const Row& row, const std::string& path) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = v[static_cast<size_t>(r * 4 + c)];
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const double deviation = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (deviation > kOrthonormalityTolerance || R.determinant() < 0)
    throw InputError(where(path, row.line_number) + "the 3x3 part is not a rotation matrix (|R^T R - I| = " +
                     std::to_string(deviation) + ", det = " + std::to_string(R.determinant()) + ")");
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  T.topLeftCorner<3, 3>() = svd.matrixU() * svd.matrixV().transpose();
  return T;
}

}  // namespace

const char* trajectory_format_name(TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::Auto: return "auto";
    case TrajectoryFormat::Tum: return "tum";
    case TrajectoryFormat::Kitti: return "kitti";
  }
  return "?";
}

TrajectoryFormat parse_trajectory_format(const std::string& word) {
  for (TrajectoryFormat f : {TrajectoryFormat::Auto, TrajectoryFormat::Tum, TrajectoryFormat::Kitti})
    if (word == trajectory_format_name(f)) return f;
  throw ConfigError("unknown trajectory format '" + word + "' (auto|tum|kitti)");
}

TrajectoryFormat detect_trajectory_format(const std::string& path) {
  const std::vector<Row> rows = read_rows(path);
  return format_from_columns(rows.front(), path);
}

Trajectory read_trajectory(const std::string& path, TrajectoryFormat format) {
  const std::vector<Row> rows = read_rows(path);
  Trajectory trajectory;
  trajectory.path = path;
  trajectory.format = format == TrajectoryFormat::Auto ? format_from_columns(rows.front(), path) : format;
  const bool tum = trajectory.format == TrajectoryFormat::Tum;
  for (const Row& row : rows) {
    require_columns(row, path, trajectory.format);
    const std::vector<double> v = parse_numbers(row, path);
    if (tum) {
      // Association binary-searches the stamps and steps are consecutive poses: order is required.
      if (!trajectory.timestamps_s.empty() && v[0] <= trajectory.timestamps_s.back())
        throw InputError(where(path, row.line_number) + "timestamp " + row.fields[0] +
                         " is not after the previous row's (timestamps must increase)");
      trajectory.timestamps_s.push_back(v[0]);
      trajectory.T_world_body.push_back(tum_pose(v, row, path));
    } else {
      trajectory.T_world_body.push_back(kitti_pose(v, row, path));
    }
  }
  return trajectory;
}

}  // namespace lvo::eval
