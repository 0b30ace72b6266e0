// The CLI as users run it: exit codes 0 / 2 (usage, config) / 3 (input), files written.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "cli_runner.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;
using lvo::test::run_lvo;

namespace {
std::string config(const std::string& name) { return (lvo::test::source_dir() / "configs" / name).string(); }
}  // namespace

TEST(Cli, EveryShippedConfigPassesCheck) {
  size_t n = 0;
  for (const auto& entry : fs::directory_iterator(lvo::test::source_dir() / "configs")) {
    if (entry.path().extension() != ".yaml") continue;
    ++n;
    const auto r = run_lvo({"check", entry.path().string()});
    EXPECT_EQ(r.exit_code, 0) << entry.path() << "\n" << r.err;
    EXPECT_NE(r.out.find(": ok"), std::string::npos) << r.out;
  }
  EXPECT_GE(n, 10u) << "the nine grid configs and default.yaml";
}

TEST(Cli, PluginsListsEveryKindAndDescribeShowsUnits) {
  const auto list = run_lvo({"plugins"});
  ASSERT_EQ(list.exit_code, 0) << list.err;
  for (const char* name : {"intensity", "ambient", "range", "reflectivity", "orb", "brisk", "klt", "ransac", "none", "umeyama"})
    EXPECT_NE(list.out.find(std::string(" ") + name + " "), std::string::npos) << name << " missing in:\n" << list.out;
  const auto describe = run_lvo({"plugins", "describe", "ransac"});
  ASSERT_EQ(describe.exit_code, 0) << describe.err;
  EXPECT_NE(describe.out.find("inlier_threshold_m"), std::string::npos) << describe.out;
  EXPECT_NE(describe.out.find(" m, default"), std::string::npos) << describe.out;
  const auto unknown = run_lvo({"plugins", "describe", "orbb"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("did you mean 'orb'?"), std::string::npos) << unknown.err;
}

TEST(Cli, UsageErrorsExitWith2) {
  EXPECT_EQ(run_lvo({}).exit_code, 2);
  EXPECT_EQ(run_lvo({"frobnicate"}).exit_code, 2);
  const auto r = run_lvo({"run", "-c", config("orb_intensity.yaml")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing required option --input"), std::string::npos) << r.err;
  const auto bad_opt = run_lvo({"run", "--confg", "x"});
  EXPECT_EQ(bad_opt.exit_code, 2);
  EXPECT_NE(bad_opt.err.find("unknown option --confg"), std::string::npos) << bad_opt.err;
}

TEST(Cli, BadConfigExitsWith2NamingTheFile) {
  lvo::test::TempDir dir;
  const std::string path = (dir.path() / "bad.yaml").string();
  std::ofstream(path) << "nodes:\n  image: {kind: projector, plugin: intensty}\n";
  const auto r = run_lvo({"check", path});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(path + ":2: nodes.image.plugin"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("did you mean 'intensity'?"), std::string::npos) << r.err;
}

TEST(Cli, BadInputExitsWith3) {
  lvo::test::TempDir dir;
  const std::string pcap = (dir.path() / "garbage.pcap").string();
  std::ofstream(pcap) << "definitely not a capture file";
  std::ofstream((dir.path() / "garbage.json").string()) << "{}";
  const auto r = run_lvo({"run", "-c", config("orb_intensity.yaml"), "-i", pcap, "-o", (dir.path() / "out").string()});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("garbage"), std::string::npos) << r.err;
  const auto missing = run_lvo({"run", "-c", config("orb_intensity.yaml"), "-i", "/nonexistent.pcap", "-o", (dir.path() / "o2").string()});
  EXPECT_EQ(missing.exit_code, 3) << missing.err;
}

TEST(Cli, RunOnTheRealThreeScanRecordingWritesThreePoses) {
  LVO_REQUIRE_OUSTER_DATA(data);
  lvo::test::TempDir dir;
  const fs::path out = dir.path() / "run";
  const auto r = run_lvo({"run", "-c", config("default.yaml"), "-i", (data / "pcaps/OS-1-128_v2.3.0_1024x10_lb_n3.pcap").string(),
                          "-m", (data / "pcaps/OS-1-128_v2.3.0_1024x10.json").string(), "-o", out.string(), "--map",
                          (out / "map.ply").string(), "--map-max-points", "50000"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto tum = lvo::test::data_lines((out / "trajectory.tum").string());
  ASSERT_EQ(tum.size(), 3u);
  EXPECT_EQ(lvo::test::data_lines((out / "trajectory.kitti").string()).size(), 3u);
  const auto diag = lvo::test::data_lines((out / "diagnostics.csv").string());
  ASSERT_EQ(diag.size(), 4u);  // header + 3 scans
  EXPECT_NE(diag[2].find(",ok,"), std::string::npos) << diag[2];
  EXPECT_NE(diag[3].find(",ok,"), std::string::npos) << diag[3];
  // The first pose is the origin; timestamps increase by ~0.1 s (10 Hz).
  double t0 = 0, t1 = 0, x = 1, y = 1, z = 1;
  ASSERT_EQ(std::sscanf(tum[0].c_str(), "%lf %lf %lf %lf", &t0, &x, &y, &z), 4);
  EXPECT_EQ(x, 0.0);
  ASSERT_EQ(std::sscanf(tum[1].c_str(), "%lf", &t1), 1);
  EXPECT_NEAR(t1 - t0, 0.1, 0.005);
  EXPECT_TRUE(fs::exists(out / "run_summary.json"));
  // The map: a binary PLY bounded by --map-max-points, holding the scans' points.
  const std::string ply = lvo::test::read_text((out / "map.ply").string());
  ASSERT_EQ(ply.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u) << ply.substr(0, 80);
  const size_t at = ply.find("element vertex ");
  ASSERT_NE(at, std::string::npos);
  const long vertices = std::stol(ply.substr(at + 15));
  EXPECT_GT(vertices, 10000);
  EXPECT_LE(vertices, 50000);
  EXPECT_FALSE(fs::exists(out / "map.ply.tmp"));
}

// With --threads 2 the frontends detect (prepare) on the projecting thread while the previous
// scan is matched; keyframes keep one reference for several scans. Nothing may change a digit.
TEST(Cli, TwoThreadsWriteTheSameTrajectoryAsOne) {
  LVO_REQUIRE_OUSTER_DATA(data);
  lvo::test::TempDir dir;
  std::vector<std::string> configs = {config("orb_ambient.yaml"), config("default.yaml"), config("brisk_ambient.yaml")};
  for (const char* name : {"orb_ambient.yaml", "default.yaml"}) {  // the same with keyframes
    const fs::path keyframed = dir.path() / (std::string("keyframes_") + name);
    // (keyframes and default.yaml's keyframe anchoring do not combine: anchoring off)
    std::string yaml = lvo::test::read_text(config(name));
    const std::string anchoring = "keyframe_anchoring: true";
    if (const auto at = yaml.find(anchoring); at != std::string::npos) yaml.replace(at, anchoring.size(), "keyframe_anchoring: false");
    std::ofstream(keyframed) << yaml << "\n  keyframes: true\n";
    configs.push_back(keyframed.string());
  }
  // ... and default.yaml without its fixed-lag smoothing (each pose final at once; with it, poses
  // are written one scan late, the previous one revised).
  const fs::path causal = dir.path() / "causal_default.yaml";
  {
    std::string yaml = lvo::test::read_text(config("default.yaml"));
    const std::string smoothing = "fixed_lag_smoothing: true";
    const auto at = yaml.find(smoothing);
    ASSERT_NE(at, std::string::npos) << "default.yaml smooths";
    yaml.replace(at, smoothing.size(), "fixed_lag_smoothing: false");
    std::ofstream(causal) << yaml;
  }
  configs.push_back(causal.string());
  std::vector<std::string> one_thread;  // trajectories, in the order of configs
  for (const std::string& cfg : configs) {
    std::string tum[2];
    for (int threads = 1; threads <= 2; ++threads) {
      const fs::path out = dir.path() / (fs::path(cfg).stem().string() + "_threads_" + std::to_string(threads));
      const auto r = run_lvo({"run", "-c", cfg, "-i", (data / "pcaps/OS-1-128_v2.3.0_1024x10_lb_n3.pcap").string(), "-m",
                              (data / "pcaps/OS-1-128_v2.3.0_1024x10.json").string(), "-o", out.string(), "--threads",
                              std::to_string(threads)});
      ASSERT_EQ(r.exit_code, 0) << cfg << ": " << r.err;
      tum[threads - 1] = lvo::test::read_text((out / "trajectory.tum").string());
    }
    EXPECT_EQ(std::count(tum[0].begin(), tum[0].end(), '\n'), 1 + 3) << cfg;  // header + 3 poses
    EXPECT_EQ(tum[0], tum[1]) << cfg;
    one_thread.push_back(tum[0]);
  }
  EXPECT_NE(one_thread[3], one_thread[0]) << "keyframes must change the third pose (matched to scan 0, not 1)";
  EXPECT_NE(one_thread[4], one_thread[1]) << "keyframes must change the third pose (matched to scan 0, not 1)";
  // Smoothing revises step 0 -> 1 once scan 2 is in: default.yaml's second pose is the revised
  // one; all three are written although each waits for the next scan.
  const auto pose_line = [](const std::string& tum, int k) {
    std::istringstream in(tum);
    std::string line;
    for (int i = 0; std::getline(in, line);)
      if (!line.empty() && line[0] != '#' && i++ == k) return line;
    return std::string();
  };
  EXPECT_EQ(pose_line(one_thread[1], 0), pose_line(one_thread[5], 0));
  EXPECT_NE(pose_line(one_thread[1], 1), pose_line(one_thread[5], 1)) << "smoothing must revise the second pose";
  EXPECT_EQ(run_lvo({"run", "-c", config("orb_ambient.yaml"), "-i", "x.pcap", "-o", "o", "--threads", "3"}).exit_code, 2);
}
