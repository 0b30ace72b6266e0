// `lvo eval` as a user runs it: exit codes, the table, the report folder.
#include <cstdio>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "support/test_data.hpp"
#include "synthetic_trajectories.hpp"

namespace fs = std::filesystem;

namespace lvo::test {
namespace {

struct CliResult {
  int exit_code = -1;
  std::string out, err;
};

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  q += '\'';
  return q;
}

/// Runs build/bin/lvo with `args`, capturing exit code, stdout and stderr.
CliResult run_lvo(const std::vector<std::string>& args) {
  TempDir capture("lvo_eval_cli");
  const std::string out_path = (capture.path() / "out").string(), err_path = (capture.path() / "err").string();
  std::string cmd = shell_quote(lvo_executable().string());
  for (const std::string& a : args) {
    cmd += ' ';
    cmd += shell_quote(a);
  }
  cmd += " > " + shell_quote(out_path) + " 2> " + shell_quote(err_path) + " < /dev/null";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(out_path), read_text(err_path)};
}

struct Files {
  TempDir dir;
  std::string gt, est;
  Files() {
    std::vector<Eigen::Matrix4d> steps;
    for (int i = 0; i < 150; ++i) steps.push_back(translation(1.0, 0, 0) * rotation_z(deg2rad(i % 2 ? 0.2 : -0.1)));
    gt = (dir.path() / "gt.tum").string();
    est = (dir.path() / "trajectory.tum").string();
    write_file(gt, tum_text(straight_line(151, 1.0), 10.0));
    write_file(est, tum_text(integrate(steps), 10.0));
  }
};

TEST(EvalCli, WritesTheReportAndPrintsTheTable) {
  Files f;
  const fs::path out = f.dir.path() / "report";
  const CliResult r = run_lvo({"eval", "--gt", f.gt, "--est", f.est, "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("per-step error, 150 steps"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("yaw"), std::string::npos);
  for (const char* name : {"metrics.json", "metrics.csv", "report.html", "trajectory_top.png", "trajectory_side.png",
                           "pose_over_time.png", "step_errors.png", "drift_per_length.png"})
    EXPECT_TRUE(fs::exists(out / name)) << name;
  const std::string json = read_text((out / "metrics.json").string());
  EXPECT_NE(json.find("\"step_yaw_mean_deg\": 0.05"), std::string::npos) << json.substr(0, 2000);
}

TEST(EvalCli, KittiFilesOfDifferentLengthsAreABadInput) {
  TempDir dir;
  const std::string gt = (dir.path() / "gt.txt").string(), est = (dir.path() / "est.txt").string();
  write_file(gt, kitti_text(straight_line(20, 1.0)));
  write_file(est, kitti_text(straight_line(19, 1.0)));
  const CliResult r = run_lvo({"eval", "--gt", gt, "--est", est});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("has 20 poses"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("has 19 poses"), std::string::npos) << r.err;
}

TEST(EvalCli, MalformedFileIsABadInputNamingTheLine) {
  Files f;
  write_file(f.est, "0 0 0 0 0 0 0 1\n0.1 0 0 0 0 0 1\n");
  const CliResult r = run_lvo({"eval", "--gt", f.gt, "--est", f.est});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("trajectory.tum:2: expected 8 numbers, found 7"), std::string::npos) << r.err;
}

TEST(EvalCli, BadFlagsAreUsageErrors) {
  Files f;
  EXPECT_EQ(run_lvo({"eval", "--est", f.est}).exit_code, 2);  // no --gt
  EXPECT_EQ(run_lvo({"eval", "--gt", f.gt, "--est", f.est, "--align", "se2"}).exit_code, 2);
  EXPECT_EQ(run_lvo({"eval", "--gt", f.gt, "--est", f.est, "--segments", "10,x"}).exit_code, 2);
  EXPECT_EQ(run_lvo({"eval", "--gt", f.gt, "--est", f.est, "--kitti", "--segments", "10"}).exit_code, 2);
  EXPECT_EQ(run_lvo({"eval", "--help"}).exit_code, 0);
}

TEST(EvalCli, ToleranceFlagDecidesTheAssociation) {
  Files f;
  write_file(f.est, tum_text(straight_line(151, 1.0), 10.03));  // 30 ms later clock
  EXPECT_EQ(run_lvo({"eval", "--gt", f.gt, "--est", f.est}).exit_code, 3);
  const CliResult r = run_lvo({"eval", "--gt", f.gt, "--est", f.est, "--t-max-diff", "0.04"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("151 poses associated"), std::string::npos) << r.out;
  EXPECT_EQ(run_lvo({"eval", "--gt", f.gt, "--est", f.est, "--t-offset", "-0.03"}).exit_code, 0);
}

TEST(EvalCli, InterpolateTakesTheGtAtTheEstimatesStamps) {
  Files f;
  // GT 1 m per 0.1 s straight along x; the estimate 5..41 ms into each step (varying, so that
  // taking a neighbouring GT pose instead would not align away), at its true position.
  std::string text = "# timestamp tx ty tz qx qy qz qw\n";
  for (int i = 0; i < 150; ++i) {
    const double into_s = 0.005 + 0.004 * ((i * 7) % 10);
    char line[128];
    std::snprintf(line, sizeof(line), "%.6f %.6f 0 0 0 0 0 1\n", 10.0 + 0.1 * i + into_s, i + 10.0 * into_s);
    text += line;
  }
  write_file(f.est, text);
  const fs::path out = f.dir.path() / "report";
  const CliResult r = run_lvo({"eval", "--gt", f.gt, "--est", f.est, "--interpolate", "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("150 poses associated (by timestamp, GT interpolated"), std::string::npos) << r.out;
  const std::string json = read_text((out / "metrics.json").string());
  EXPECT_NE(json.find("\"gt_interpolated\": true"), std::string::npos);
  const auto at = json.find("\"ate_rmse_m\": ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_LT(std::stod(json.substr(at + 14)), 1e-6);  // the GT between its poses is the estimate's exactly
  EXPECT_EQ(run_lvo({"eval", "--gt", f.gt, "--est", f.est, "--t-max-diff", "0.004"}).exit_code, 3)
      << "at least 5 ms from every GT stamp";
  EXPECT_EQ(run_lvo({"eval", "--gt", f.gt, "--est", f.est, "--interpolate", "--by-index"}).exit_code, 2);
  EXPECT_EQ(run_lvo({"eval", "--gt", f.gt, "--est", f.est, "--interpolate", "--t-max-gap", "0.05"}).exit_code, 3)
      << "the GT poses are 0.1 s apart";
}

TEST(CompareCli, BadCommandLinesFailBeforeAnyRun) {
  TempDir dir;
  const std::string out = (dir.path() / "out").string();
  const std::string config = (source_dir() / "configs" / "klt_ambient.yaml").string();
  EXPECT_EQ(run_lvo({"compare", "-i", "x.pcap", "-o", out}).exit_code, 2);               // no config
  EXPECT_EQ(run_lvo({"compare", "-c", "-i", "x.pcap", "-o", out}).exit_code, 2);         // -c without a file
  EXPECT_EQ(run_lvo({"compare", "-c", config, "-i", "x.pcap", "-o", out, "--jobs=-1"}).exit_code, 2);
  const CliResult bad_gt = run_lvo({"compare", "-c", config, "-i", "x.pcap", "--gt", "/nonexistent.tum", "-o", out});
  EXPECT_EQ(bad_gt.exit_code, 3) << bad_gt.err;
  EXPECT_NE(bad_gt.err.find("/nonexistent.tum"), std::string::npos) << bad_gt.err;
  EXPECT_FALSE(fs::exists(out));  // nothing was run or written
  EXPECT_EQ(run_lvo({"compare", "--help"}).exit_code, 0);
}

// Two configs on the real 3-scan OS-1-128 sample, whose KITTI poses serve as ground truth.
TEST(CompareCli, RealSampleWritesTablesOverlayAndPerRunReports) {
  LVO_REQUIRE_OUSTER_DATA(data);
  for (const char* plugin : {"lvo_frontend_klt.so", "lvo_frontend_brisk.so", "lvo_projector_ambient.so",
                             "lvo_projector_range.so", "lvo_rejector_ransac.so", "lvo_solver_umeyama.so"})
    if (!fs::exists(plugin_build_dir() / plugin)) GTEST_SKIP() << "plugin not built: " << plugin;
  const fs::path pcaps = data / "pcaps";
  TempDir dir;
  const fs::path out = dir.path() / "cmp";
  const CliResult r = run_lvo({"compare", "-c", (source_dir() / "configs" / "klt_ambient.yaml").string(), "-c",
                               (source_dir() / "configs" / "brisk_range.yaml").string(), "-i",
                               (pcaps / "OS-1-128_v2.3.0_1024x10_lb_n3.pcap").string(), "-m",
                               (pcaps / "OS-1-128_v2.3.0_1024x10.json").string(), "--gt",
                               (pcaps / "OS-1-128_v2.3.0_1024x10_lb_n3_poses_kitti.txt").string(), "-o", out.string(),
                               "-j", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string md = read_text((out / "comparison.md").string());
  EXPECT_NE(md.find("| klt_ambient |"), std::string::npos) << md;
  EXPECT_NE(md.find("| brisk_range |"), std::string::npos) << md;
  EXPECT_NE(md.find("**"), std::string::npos) << md;
  EXPECT_NE(md.find("ATE RMSE [m]"), std::string::npos) << md;
  const std::string csv = read_text((out / "comparison.csv").string());
  EXPECT_NE(csv.find("\nbest,"), std::string::npos) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);  // header, 2 configs, best
  for (const char* run : {"klt_ambient", "brisk_range"}) {
    EXPECT_TRUE(fs::exists(out / run / "trajectory.tum")) << run;
    EXPECT_TRUE(fs::exists(out / run / "eval" / "report.html")) << run;
    EXPECT_TRUE(fs::exists(out / run / "eval" / "metrics.json")) << run;
  }
  EXPECT_TRUE(fs::exists(out / "trajectories_overlay.png"));
}

}  // namespace
}  // namespace lvo::test
