// `lvo replay PCAP --to HOST:PORT`: sends a recording's lidar packets over UDP with their
// original timing (scaled by --rate), so the live path (`lvo run -i udp://...`) can be exercised
// on loopback without a sensor.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <thread>

#include <spdlog/spdlog.h>

#include "args.hpp"
#include "commands.hpp"
#include "lvo/errors.hpp"
#include "lvo/ouster/metadata_json.hpp"
#include "lvo/ouster/packet_format.hpp"
#include "lvo/ouster/pcap_file.hpp"
#include "lvo/scan_source.hpp"

namespace lvo::cli {

namespace {

const std::vector<OptionSpec>& replay_options() {
  static const std::vector<OptionSpec> specs = {
      {"to", 0, true, "destination HOST:PORT (IPv4), e.g. 127.0.0.1:7502", "HOST:PORT"},
      {"rate", 0, true, "speed factor on the recorded timing (default 1.0; 0 = as fast as possible)", "X"},
      {"meta", 'm', true, "metadata JSON: only its lidar port's packets of its size are sent (default <pcap stem>.json)", "JSON"},
      {"all", 0, false, "send every UDP datagram of the pcap, not just the lidar packets", ""},
      {"help", 'h', false, "this help", ""},
  };
  return specs;
}

sockaddr_in parse_destination(const std::string& to) {
  const auto colon = to.rfind(':');
  if (colon == std::string::npos) throw UsageError{"--to must be HOST:PORT"};
  sockaddr_in a{};
  a.sin_family = AF_INET;
  if (inet_pton(AF_INET, to.substr(0, colon).c_str(), &a.sin_addr) != 1) throw UsageError{"--to: '" + to.substr(0, colon) + "' is not an IPv4 address"};
  char* end = nullptr;
  const long port = std::strtol(to.c_str() + colon + 1, &end, 10);
  if (*end != '\0' || port < 1 || port > 65535) throw UsageError{"--to: port must be 1..65535"};
  a.sin_port = htons(static_cast<uint16_t>(port));
  return a;
}

}  // namespace

int cmd_replay(const std::vector<std::string>& argv) {
  const Args args(argv, replay_options());
  if (args.has("help")) {
    std::printf("usage: lvo replay PCAP --to HOST:PORT [--rate 1.0] [-m META.json]\n\n%s", format_options(replay_options()).c_str());
    return 0;
  }
  if (args.positionals().size() != 1) throw UsageError{"expected exactly one PCAP"};
  const std::string path = args.positionals().front();
  const sockaddr_in dest = parse_destination(args.require("to"));
  const double rate = args.get_double("rate", 1.0);
  if (!(rate >= 0.0)) throw UsageError{"--rate must be >= 0"};

  int lidar_port = 0;
  std::size_t lidar_bytes = 0;
  if (!args.has("all")) {
    const std::string meta = args.get("meta").value_or(default_metadata_path(path));
    std::error_code ec;
    if (!std::filesystem::exists(meta, ec))
      throw InputError(path + ": metadata JSON not found: tried " + meta + " (give it with -m, or send everything with --all)");
    const SensorInfo sensor = ouster::parse_metadata_file(meta);
    lidar_port = sensor.udp_port_lidar;
    lidar_bytes = ouster::make_packet_format(sensor).packet_bytes();
  }
  ouster::PcapFile pcap(path);
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) throw InputError(std::string("cannot create a UDP socket: ") + std::strerror(errno));
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  int64_t first_ns = 0;
  uint64_t sent = 0, errors = 0;
  double max_late_ms = 0.0;
  while (auto d = pcap.next_udp()) {
    if (!args.has("all") && ((lidar_port != 0 && d->dst_port != lidar_port) || d->payload.size() != lidar_bytes)) continue;
    if (sent == 0) first_ns = d->timestamp_ns;
    if (rate > 0.0) {
      const auto due = start + std::chrono::nanoseconds(static_cast<int64_t>(static_cast<double>(d->timestamp_ns - first_ns) / rate));
      std::this_thread::sleep_until(due);
      max_late_ms = std::max(max_late_ms, std::chrono::duration<double, std::milli>(Clock::now() - due).count());
    }
    if (::sendto(fd, d->payload.data(), d->payload.size(), 0, reinterpret_cast<const sockaddr*>(&dest), sizeof dest) < 0) ++errors;
    ++sent;
  }
  ::close(fd);
  const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  spdlog::info("replay: sent {} packets in {:.2f} s ({} send errors, at most {:.1f} ms behind schedule)", sent, wall_s,
               errors, max_late_ms);
  if (sent == 0) throw InputError(path + ": no lidar packet to send (check -m, or use --all)");
  std::printf("%llu\n", static_cast<unsigned long long>(sent));
  return errors ? 3 : 0;
}

}  // namespace lvo::cli

LVO_REGISTER_COMMAND("replay", lvo::cli::cmd_replay, "send a pcap's lidar packets over UDP with their original timing");
