// The command line: `lvo sim` -> `lvo run` -> `lvo eval` works with no other argument; bad
// arguments exit 2, bad files exit 3; `lvo demo` simulates once and then reuses its recording.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "sim_test_helpers.hpp"
#include "support/test_data.hpp"

namespace {

namespace fs = std::filesystem;
using lvo::sim::test::run_lvo;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(SimCli, SimThenRunThenEvalNeedNoOtherArgument) {
  lvo::test::TempDir dir("lvo_sim_cli");
  const fs::path rec = dir.path() / "rec", out = dir.path() / "out";
  const std::string log = (dir.path() / "log.txt").string();
  ASSERT_EQ(run_lvo({"sim", "--scene", "corridor", "--trajectory", "loop", "--scans", "6", "-o", rec.string()}, log), 0)
      << slurp(log);
  for (const char* f : {"scan.pcap", "scan.json", "gt.tum", "gt.kitti", "sim.json"}) EXPECT_TRUE(fs::exists(rec / f)) << f;
  const std::string config = (lvo::test::source_dir() / "configs" / "default.yaml").string();
  ASSERT_EQ(run_lvo({"run", "-c", config, "-i", (rec / "scan.pcap").string(), "-o", out.string(), "--no-progress"}, log), 0)
      << slurp(log);
  ASSERT_EQ(run_lvo({"eval", "--gt", (rec / "gt.tum").string(), "--est", (out / "trajectory.tum").string()}, log), 0)
      << slurp(log);
  EXPECT_NE(slurp(log).find("6 poses associated"), std::string::npos) << slurp(log);
}

TEST(SimCli, BadArgumentsExit2AndBadFilesExit3) {
  lvo::test::TempDir dir("lvo_sim_cli");
  const std::string o = (dir.path() / "x").string();
  EXPECT_EQ(run_lvo({"sim", "--scene", "moon", "-o", o}), 2);
  EXPECT_EQ(run_lvo({"sim", "--trajectory", "fly", "-o", o}), 2);
  EXPECT_EQ(run_lvo({"sim", "--scans", "0", "-o", o}), 2);
  EXPECT_EQ(run_lvo({"sim", "--scans", "ten", "-o", o}), 2);
  EXPECT_EQ(run_lvo({"sim", "--profile", "RNG99", "-o", o}), 2);
  EXPECT_EQ(run_lvo({"sim", "--scans", "2"}), 2) << "-o is required";
  EXPECT_EQ(run_lvo({"sim", "--bogus", "-o", o}), 2);
  EXPECT_EQ(run_lvo({"sim", "--meta", (dir.path() / "none.json").string(), "-o", o}), 3);
  const fs::path broken = dir.path() / "broken.json";
  std::ofstream(broken) << "{\"lidar_mode\": \"1024x10\", \"beam_altitude_angles\": [1, 2]}";
  EXPECT_EQ(run_lvo({"sim", "--meta", broken.string(), "-o", o}), 3);
  EXPECT_EQ(run_lvo({"demo", "--scans", "1"}), 2);
  EXPECT_EQ(run_lvo({"sim", "--help"}), 0);
}

TEST(SimCli, DemoSimulatesOnceThenReusesTheRecording) {
  lvo::test::TempDir dir("lvo_sim_demo");
  const fs::path out = dir.path() / "demo";
  const std::string log = (dir.path() / "log.txt").string();
  ASSERT_EQ(run_lvo({"demo", "--scans", "8", "-o", out.string()}, log), 0) << slurp(log);
  const std::string first = slurp(log);
  for (const char* headline : {"ATE:", "per-step error:", "drift:", "speed:", "output:"})
    EXPECT_NE(first.find(headline), std::string::npos) << headline << " missing from:\n" << first;
  EXPECT_TRUE(fs::exists(out / "sim-urban-walk-8-1" / "sim.json"));
  EXPECT_TRUE(fs::exists(out / "run" / "trajectory.tum"));
  EXPECT_TRUE(fs::exists(out / "report" / "report.html"));
  EXPECT_TRUE(fs::exists(out / "report" / "trajectory_top.png"));
  ASSERT_EQ(run_lvo({"demo", "--scans", "8", "-o", out.string()}, log), 0) << slurp(log);
  EXPECT_NE(slurp(log).find("cached"), std::string::npos) << slurp(log);
}

}  // namespace
