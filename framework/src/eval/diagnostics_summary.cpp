#include "lvo/eval/diagnostics_summary.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "lvo/errors.hpp"

namespace lvo::eval {

namespace {

/// One CSV record; quoted fields may hold commas (the trailing `message` column does).
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) fields.emplace_back();
    else if (c != '\r') fields.back() += c;
  }
  return fields;
}

struct Table {
  std::map<std::string, size_t> column;
  size_t width = 0;
};

double number_at(const std::vector<std::string>& row, const Table& t, const std::string& name, const std::string& path,
                 size_t line_number) {
  const std::string& f = row[t.column.at(name)];
  double v = 0;
  const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
  if (ec != std::errc() || end != f.data() + f.size())
    throw InputError(path + ":" + std::to_string(line_number) + ": column " + name + ": '" + f + "' is not a number");
  return v;
}

/// The string value of "key": "value" in a flat JSON object (run_summary.json is written by
/// the runner in exactly that shape; no general JSON parser is needed for it).
std::optional<std::string> json_string(const std::string& text, const std::string& key) {
  const size_t k = text.find("\"" + key + "\"");
  if (k == std::string::npos) return std::nullopt;
  const size_t open = text.find('"', text.find(':', k) + 1);
  if (open == std::string::npos) return std::nullopt;
  std::string value;
  for (size_t i = open + 1; i < text.size(); ++i) {
    if (text[i] == '\\' && i + 1 < text.size()) value += text[++i];
    else if (text[i] == '"') return value;
    else value += text[i];
  }
  return std::nullopt;
}

std::optional<double> json_number(const std::string& text, const std::string& key) {
  const size_t k = text.find("\"" + key + "\"");
  if (k == std::string::npos) return std::nullopt;
  size_t i = text.find(':', k);
  if (i == std::string::npos) return std::nullopt;
  ++i;
  while (i < text.size() && text[i] == ' ') ++i;
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data() + i, text.data() + text.size(), v);
  if (ec != std::errc()) return std::nullopt;
  return v;
}

}  // namespace

RunSpeed read_diagnostics_summary(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open diagnostics file: " + std::strerror(errno));
  std::string line;
  if (!std::getline(in, line)) throw InputError(path + ": empty diagnostics file (no header)");
  Table table;
  const std::vector<std::string> header = split_csv(line);
  table.width = header.size();
  for (size_t c = 0; c < header.size(); ++c) table.column[header[c]] = c;
  for (const char* name : {"status", "matches", "lifted", "inliers", "inlier_ratio"})
    if (!table.column.count(name)) throw InputError(path + ":1: missing column '" + std::string(name) + "'");
  for (const char* name : kStageColumns)
    if (!table.column.count(name)) throw InputError(path + ":1: missing column '" + std::string(name) + "'");

  RunSpeed s;
  s.path = path;
  size_t steps = 0;
  size_t line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> row = split_csv(line);
    if (row.size() != table.width)
      throw InputError(path + ":" + std::to_string(line_number) + ": " + std::to_string(row.size()) +
                       " fields, the header has " + std::to_string(table.width));
    ++s.scans;
    for (size_t k = 0; k < kStageColumns.size(); ++k)
      s.mean_stage_ms[k] += number_at(row, table, kStageColumns[k], path, line_number);
    const std::string& status = row[table.column.at("status")];
    if (status == "ok") ++s.steps_ok;
    if (status == "fallback") ++s.fallbacks;
    if (status != "ok" && status != "fallback") continue;  // "first": no step, no matching
    ++steps;
    s.matches_per_scan += number_at(row, table, "matches", path, line_number);
    s.lifted_per_scan += number_at(row, table, "lifted", path, line_number);
    s.inliers_per_scan += number_at(row, table, "inliers", path, line_number);
    s.inlier_ratio += number_at(row, table, "inlier_ratio", path, line_number);
  }
  if (s.scans == 0) throw InputError(path + ": no rows after the header");
  for (double& ms : s.mean_stage_ms) ms /= static_cast<double>(s.scans);
  s.ms_per_scan = s.mean_stage_ms.back();
  s.fps = s.ms_per_scan > 0 ? 1000.0 / s.ms_per_scan : 0.0;
  if (steps > 0) {
    const double n = static_cast<double>(steps);
    s.matches_per_scan /= n;
    s.lifted_per_scan /= n;
    s.inliers_per_scan /= n;
    s.inlier_ratio /= n;
  }
  return s;
}

std::optional<RunInfo> read_run_summary(const std::string& path) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  RunInfo info;
  const auto config = json_string(text, "config");
  const auto input = json_string(text, "input");
  if (!config || !input) throw InputError(path + ": not an lvo run summary (no \"config\"/\"input\" strings)");
  info.config = *config;
  info.input = *input;
  info.wall_s = json_number(text, "wall_s").value_or(0.0);
  return info;
}

}  // namespace lvo::eval
