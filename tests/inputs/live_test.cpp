// Live sensor path on loopback: packets sent to a UdpScanSource become the same scans as the pcap
// path; lost packets are counted; `lvo replay` into `lvo run -i udp://...` gives the offline
// trajectory; Ctrl-C ends a live run cleanly with its outputs written.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <random>
#include <thread>

#include "e2e/cli_runner.hpp"
#include "inputs/input_test_util.hpp"
#include "lvo/errors.hpp"
#include "lvo/ouster/metadata_json.hpp"
#include "lvo/ouster/pcap_file.hpp"
#include "lvo/sources/udp_scan_source.hpp"
#include "support/test_data.hpp"

using namespace lvo;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

std::vector<std::vector<uint8_t>> lidar_packets(const test::SamplePcap& s) {
  const SensorInfo sensor = ouster::parse_metadata_file(s.json.string());
  ouster::PcapFile pcap(s.pcap.string());
  std::vector<std::vector<uint8_t>> out;
  while (auto d = pcap.next_udp())
    if (d->dst_port == sensor.udp_port_lidar) out.push_back(std::move(d->payload));
  return out;
}

void send_all(uint16_t port, const std::vector<std::vector<uint8_t>>& packets, const std::vector<bool>& skip = {}) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  for (std::size_t i = 0; i < packets.size(); ++i) {
    if (!skip.empty() && skip[i]) continue;
    ::sendto(fd, packets[i].data(), packets[i].size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
    if (i % 8 == 7) std::this_thread::sleep_for(1ms);  // stay far below the loopback buffer
  }
  ::close(fd);
}

/// A free UDP port right now (bind to 0 and read it back): the child binds it a moment later.
uint16_t free_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

/// Starts `lvo args...` in the background with stderr to a file; returns its pid.
pid_t spawn_lvo(const std::vector<std::string>& args, const fs::path& err) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen(err.c_str(), "w", stderr);
    std::freopen("/dev/null", "w", stdout);
    std::vector<char*> argv;
    const std::string exe = test::lvo_executable().string();
    argv.push_back(const_cast<char*>(exe.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    std::_Exit(127);
  }
  return pid;
}

bool wait_for_text(const fs::path& file, const std::string& text, std::chrono::seconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (test::read_text(file.string()).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

/// Waits for the child at most `limit`, killing it after that. Exit code, or -1 if killed.
int wait_child(pid_t pid, std::chrono::seconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  int status = 0;
  while (std::chrono::steady_clock::now() < end) {
    if (::waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::this_thread::sleep_for(20ms);
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return -1;
}

}  // namespace

TEST(Live, PacketsOnLoopbackBecomeThePcapScans) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto s = test::lb_n3(data);
  SourceOptions o;
  o.metadata_path = s.json.string();
  o.live_idle_timeout_s = 0.5;
  const auto expected = test::read_all_scans(s.pcap.string(), o);
  auto sensor = std::make_shared<const SensorInfo>(ouster::parse_metadata_file(s.json.string()));
  sources::UdpScanSource live("udp://127.0.0.1:0", sensor, o);
  ASSERT_NE(live.port(), 0);
  std::thread sender([&] { send_all(live.port(), lidar_packets(s)); });
  const auto actual = test::read_all_scans(live);
  sender.join();
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) test::expect_same_scan(expected[i], actual[i]);
  const auto st = live.stats();
  EXPECT_EQ(st.datagrams, 192u);
  EXPECT_EQ(st.missing_packets, 0u);
  EXPECT_EQ(st.kernel_drops, 0u);
  EXPECT_EQ(st.frames_skipped_behind, 0u);
}

TEST(Live, LostPacketsAreCounted) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto s = test::lb_n3(data);
  SourceOptions o;
  o.live_idle_timeout_s = 0.5;
  auto sensor = std::make_shared<const SensorInfo>(ouster::parse_metadata_file(s.json.string()));
  sources::UdpScanSource live("udp://127.0.0.1:0", sensor, o);
  const auto packets = lidar_packets(s);
  std::vector<bool> skip(packets.size(), false);
  skip[70] = skip[71] = skip[130] = true;  // inside frames 2 and 3 (frame 1 = packets 0..63)
  std::thread sender([&] { send_all(live.port(), packets, skip); });
  const auto scans = test::read_all_scans(live);
  sender.join();
  EXPECT_EQ(scans.size(), 3u);  // 2 of 64 packets missing is within the 10% tolerance
  EXPECT_EQ(live.stats().missing_packets, 3u);
}

TEST(Live, ReplayIntoLvoRunGivesTheOfflineTrajectory) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto s = test::lb_n3(data);
  test::TempDir dir;
  const std::string config = (test::source_dir() / "configs" / "default.yaml").string();
  const auto offline = test::run_lvo({"run", "-c", config, "-i", s.pcap.string(), "-m", s.json.string(), "-o",
                                      (dir.path() / "offline").string(), "--no-progress"});
  ASSERT_EQ(offline.exit_code, 0) << offline.err;
  const uint16_t port = free_port();
  const auto err = dir.path() / "live.err";
  const pid_t pid = spawn_lvo({"run", "-c", config, "-i", "udp://127.0.0.1:" + std::to_string(port), "-m", s.json.string(), "-o",
                               (dir.path() / "live").string(), "--idle-timeout", "1", "--no-progress"},
                              err);
  ASSERT_TRUE(wait_for_text(err, "listening on", 20s)) << test::read_text(err.string());
  const auto replay = test::run_lvo({"replay", s.pcap.string(), "-m", s.json.string(), "--to", "127.0.0.1:" + std::to_string(port),
                                     "--rate", "4"});
  EXPECT_EQ(replay.exit_code, 0) << replay.err;
  EXPECT_EQ(wait_child(pid, 30s), 0) << test::read_text(err.string());
  const std::string log = test::read_text(err.string());
  EXPECT_NE(log.find("dropped packets: 0 lost + 0 kernel"), std::string::npos) << log;
  EXPECT_NE(log.find("keeping up"), std::string::npos) << log;
  const auto want = test::data_lines((dir.path() / "offline" / "trajectory.tum").string());
  ASSERT_EQ(want.size(), 3u);
  EXPECT_EQ(test::data_lines((dir.path() / "live" / "trajectory.tum").string()), want);
}

TEST(Live, CtrlCEndsTheRunWithItsOutputsWritten) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto s = test::lb_n3(data);
  test::TempDir dir;
  const std::string config = (test::source_dir() / "configs" / "default.yaml").string();
  const uint16_t port = free_port();
  const auto err = dir.path() / "live.err";
  const pid_t pid = spawn_lvo({"run", "-c", config, "-i", "udp://127.0.0.1:" + std::to_string(port), "-m", s.json.string(), "-o",
                               (dir.path() / "live").string(), "--no-progress"},
                              err);
  ASSERT_TRUE(wait_for_text(err, "listening on", 20s)) << test::read_text(err.string());
  send_all(port, lidar_packets(s));
  // Frames 1 and 2 complete (frame 3 would need a 4th frame's first packet or the idle timeout).
  const auto traj = dir.path() / "live" / "trajectory.tum";
  const auto end = std::chrono::steady_clock::now() + 20s;
  while (test::data_lines(traj.string()).size() < 2 && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(20ms);
  ::kill(pid, SIGINT);
  EXPECT_EQ(wait_child(pid, 20s), 0) << test::read_text(err.string());
  EXPECT_EQ(test::data_lines(traj.string()).size(), 2u);
  EXPECT_TRUE(fs::exists(dir.path() / "live" / "run_summary.json"));
  EXPECT_NE(test::read_text(err.string()).find("interrupted (Ctrl-C)"), std::string::npos);
}

TEST(Live, BadUrlsAndMissingMetadataAreUsageErrors) {
  EXPECT_THROW(sources::parse_udp_url("udp://127.0.0.1"), ConfigError);
  EXPECT_THROW(sources::parse_udp_url("udp://host.example:7502"), ConfigError);
  EXPECT_THROW(sources::parse_udp_url("udp://127.0.0.1:70000"), ConfigError);
  EXPECT_EQ(sources::parse_udp_url("udp://:7502").host, "0.0.0.0");
  EXPECT_THROW(open_scan_source("udp://127.0.0.1:0", {}), ConfigError);
}
