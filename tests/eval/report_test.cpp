// metrics.json / metrics.csv / report.html / PNGs of one evaluation, and the diagnostics summary.
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "lvo/errors.hpp"
#include "lvo/eval/diagnostics_summary.hpp"
#include "lvo/eval/report.hpp"
#include "support/test_data.hpp"
#include "synthetic_trajectories.hpp"

namespace fs = std::filesystem;

namespace lvo::test {
namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The number after "key": at the top level of metrics.json (our writer puts one per line).
std::optional<double> json_number(const std::string& json, const std::string& key) {
  const std::regex re("\n  \"" + key + "\": (-?[0-9.eE+-]+)");
  std::smatch m;
  if (!std::regex_search(json, m, re)) return std::nullopt;
  return std::stod(m[1]);
}

const char* kDiagnostics =
    "scan,timestamp_s,status,features_prev,features_cur,matches,lifted,inliers,inlier_ratio,rmse_m,condition,"
    "step_translation_m,project_ms,detect_ms,match_ms,lift_ms,reject_ms,solve_ms,total_ms,message\n"
    "0,0.0,first,0,500,0,0,0,0.0,0,0,0,1.0,2.0,0.0,0.0,0.0,0.0,4.0,\"\"\n"
    "1,0.1,ok,500,500,200,180,90,0.5000,0.01,10,1.0,1.0,2.0,3.0,1.0,1.0,0.5,10.0,\"\"\n"
    "2,0.2,fallback,500,500,100,60,30,0.5000,0,0,0,1.0,2.0,3.0,1.0,1.0,0.5,10.0,\"too few inliers, 3 < 8\"\n"
    "3,0.3,ok,500,500,300,300,240,0.8000,0.01,10,1.0,1.0,2.0,3.0,1.0,1.0,0.5,16.0,\"\"\n";

/// A 30 m wavy GT and an estimate with a small yaw drift, as files in `dir` with a diagnostics.csv.
eval::Evaluation sample_evaluation(const fs::path& dir) {
  std::vector<Eigen::Matrix4d> gt_steps, est_steps;
  for (int i = 0; i < 60; ++i) {
    gt_steps.push_back(translation(0.5, 0.0, 0.01) * rotation_z(0.02 * std::sin(0.2 * i)));
    est_steps.push_back(gt_steps.back() * rotation_z(deg2rad(0.05)));
  }
  write_file((dir / "gt.tum").string(), tum_text(integrate(gt_steps)));
  write_file((dir / "trajectory.tum").string(), tum_text(integrate(est_steps)));
  write_file((dir / "diagnostics.csv").string(), kDiagnostics);
  eval::Evaluation e = eval::evaluate(eval::read_trajectory((dir / "gt.tum").string()),
                                      eval::read_trajectory((dir / "trajectory.tum").string()), eval::EvalOptions{});
  e.speed = eval::read_diagnostics_summary((dir / "diagnostics.csv").string());
  e.title = "unit_config on synthetic.pcap";
  return e;
}

TEST(Diagnostics, SummaryAveragesStepsAndTimes) {
  TempDir dir;
  write_file((dir.path() / "diagnostics.csv").string(), kDiagnostics);
  const eval::RunSpeed s = eval::read_diagnostics_summary((dir.path() / "diagnostics.csv").string());
  EXPECT_EQ(s.scans, 4u);
  EXPECT_EQ(s.steps_ok, 2u);
  EXPECT_EQ(s.fallbacks, 1u);
  EXPECT_DOUBLE_EQ(s.ms_per_scan, 10.0);  // (4 + 10 + 10 + 16) / 4
  EXPECT_DOUBLE_EQ(s.fps, 100.0);
  EXPECT_DOUBLE_EQ(s.mean_stage_ms[2], 2.25);  // match_ms (0 + 3 + 3 + 3) / 4
  EXPECT_DOUBLE_EQ(s.matches_per_scan, 200.0);  // the first scan has no step
  EXPECT_DOUBLE_EQ(s.inliers_per_scan, 120.0);
  EXPECT_DOUBLE_EQ(s.inlier_ratio, 0.6);
}

TEST(Diagnostics, MalformedFilesNameTheLine) {
  TempDir dir;
  const std::string path = (dir.path() / "diagnostics.csv").string();
  write_file(path, "scan,status,matches\n0,ok,1\n");
  try {
    eval::read_diagnostics_summary(path);
    FAIL() << "missing columns accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":1: missing column"), std::string::npos) << e.what();
  }
  std::string text = kDiagnostics;
  text += "4,0.4,ok,1,1,x,1,1,1,0,0,0,1,1,1,1,1,1,1,\"\"\n";
  write_file(path, text);
  try {
    eval::read_diagnostics_summary(path);
    FAIL() << "non-number accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":6: column matches: 'x' is not a number"), std::string::npos) << e.what();
  }
}

TEST(Report, MetricsJsonHasTheRequiredKeysWithTheComputedValues) {
  TempDir dir;
  const eval::Evaluation e = sample_evaluation(dir.path());
  const std::string json = eval::metrics_json(e);
  for (const char* key : {"ate_rmse_m", "step_t_rmse_m", "step_r_rmse_deg", "drift_t_pct", "drift_r_deg_per_m", "num_poses",
                          "step_yaw_mean_deg", "step_x_std_m", "drift_10m_t_pct", "rpe_t_rmse_m", "fps", "match_ms",
                          "inlier_ratio"})
    EXPECT_TRUE(json_number(json, key).has_value()) << key << "\n" << json;
  EXPECT_DOUBLE_EQ(*json_number(json, "num_poses"), 61.0);
  EXPECT_NEAR(*json_number(json, "step_yaw_mean_deg"), 0.05, 1e-6);
  EXPECT_NEAR(*json_number(json, "ate_rmse_m"), e.ape.t.rmse, 1e-9 * std::max(1.0, e.ape.t.rmse));
  EXPECT_NEAR(*json_number(json, "drift_t_pct"), e.drift.t_pct, 1e-8);
  // Lengths the 30 m path cannot hold are null, not 0.
  EXPECT_NE(json.find("\"drift_40m_t_pct\": null"), std::string::npos);
  EXPECT_NE(json.find("\"segments\": ["), std::string::npos);
  EXPECT_NE(json.find("\"axes\": {"), std::string::npos);
}

TEST(Report, MetricsCsvHasOneRowPerMetric) {
  TempDir dir;
  const eval::Evaluation e = sample_evaluation(dir.path());
  const std::string csv = eval::metrics_csv(e);
  EXPECT_EQ(csv.rfind("metric,value,unit\n", 0), 0u);
  EXPECT_NE(csv.find("\nnum_poses,61,\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\ndrift_40m_t_pct,,%\n"), std::string::npos) << csv;
  const size_t rows = static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n'));
  EXPECT_EQ(rows, eval::flat_metrics(e).size() + 1);
}

TEST(Report, PngsAreProducedNonTrivialAndReferencedByTheHtml) {
  TempDir dir;
  const eval::Evaluation e = sample_evaluation(dir.path());
  const fs::path report = dir.path() / "report";
  eval::write_evaluation_report(e, report.string());
  const std::string html = slurp(report / "report.html");
  const std::vector<std::pair<std::string, cv::Size>> expected = {{"trajectory_top.png", {1100, 1000}},
                                                                  {"trajectory_side.png", {1200, 700}},
                                                                  {"pose_over_time.png", {1400, 1000}},
                                                                  {"step_errors.png", {1400, 900}},
                                                                  {"drift_per_length.png", {1400, 650}}};
  for (const auto& [name, size] : expected) {
    const cv::Mat img = cv::imread((report / name).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty()) << name;
    EXPECT_EQ(img.size(), size) << name;
    // Not blank: a good share of non-white pixels, and the estimate's colour is drawn.
    cv::Mat gray;
    cv::extractChannel(img, gray, 0);
    const double non_white = 1.0 - static_cast<double>(cv::countNonZero(gray == 255)) / static_cast<double>(gray.total());
    EXPECT_GT(non_white, 0.02) << name;
    cv::Mat blue_mask;
    cv::inRange(img, cv::Scalar(170, 105, 0), cv::Scalar(186, 123, 8), blue_mask);  // series_color(0), BGR (178,114,0)
    EXPECT_GT(cv::countNonZero(blue_mask), 200) << name;
    EXPECT_NE(html.find("href=\"" + name + "\""), std::string::npos) << name;
  }
  EXPECT_GE(static_cast<size_t>(std::count(html.begin(), html.end(), '\n')), 10u);
  size_t embedded = 0;
  for (size_t p = html.find("data:image/png;base64,"); p != std::string::npos; p = html.find("data:image/png;base64,", p + 1))
    ++embedded;
  EXPECT_EQ(embedded, expected.size());  // self-contained
  EXPECT_NE(html.find("unit_config on synthetic.pcap"), std::string::npos);
  EXPECT_TRUE(fs::exists(report / "metrics.json"));
  EXPECT_TRUE(fs::exists(report / "metrics.csv"));
}

TEST(Report, SummaryTableListsEverySection) {
  TempDir dir;
  const std::string table = eval::format_summary_table(sample_evaluation(dir.path()));
  for (const char* s : {"per-step error", "yaw", "drift", "ATE", "RPE", "speed", "inlier ratio"})
    EXPECT_NE(table.find(s), std::string::npos) << s << "\n" << table;
}

}  // namespace
}  // namespace lvo::test
