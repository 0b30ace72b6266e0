#include "lvo/sources/udp_scan_source.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <vector>

#include <spdlog/spdlog.h>

#include "lvo/errors.hpp"
#include "lvo/ouster/metadata_json.hpp"
#include "lvo/ouster/scan_builder.hpp"

namespace lvo::sources {

namespace {

std::atomic<bool> g_sigint{false};
extern "C" void on_sigint(int) { g_sigint = true; }

using Clock = std::chrono::steady_clock;
double ms_between(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

}  // namespace

bool interrupted() { return g_sigint; }

UdpEndpoint parse_udp_url(const std::string& url) {
  const std::string prefix = "udp://";
  if (url.rfind(prefix, 0) != 0) throw ConfigError(url + ": expected udp://HOST:PORT");
  const std::string rest = url.substr(prefix.size());
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos) throw ConfigError(url + ": expected udp://HOST:PORT (no port)");
  UdpEndpoint e;
  e.host = rest.substr(0, colon);
  if (e.host.empty() || e.host == "*") e.host = "0.0.0.0";
  const std::string port = rest.substr(colon + 1);
  char* end = nullptr;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (port.empty() || *end != '\0' || p < 0 || p > 65535) throw ConfigError(url + ": port '" + port + "' is not 0..65535");
  e.port = static_cast<uint16_t>(p);
  in_addr probe{};
  if (inet_pton(AF_INET, e.host.c_str(), &probe) != 1) throw ConfigError(url + ": host '" + e.host + "' is not an IPv4 address");
  return e;
}

UdpScanSource::UdpScanSource(const std::string& url, std::shared_ptr<const SensorInfo> sensor, const SourceOptions& options,
                             std::size_t max_queued_frames)
    : url_(url),
      sensor_(std::move(sensor)),
      batcher_(sensor_, options.max_missing_column_fraction, "live"),
      lut_(ouster::make_xyz_lut(*sensor_)),
      idle_timeout_s_(options.live_idle_timeout_s),
      max_queued_(std::max<std::size_t>(1, max_queued_frames)) {
  const UdpEndpoint ep = parse_udp_url(url);
  fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd_ < 0) throw InputError(url + ": cannot create a UDP socket: " + std::strerror(errno));
  const int one = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  ::setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one);  // kernel reports its drops per datagram
  const int rcvbuf = 16 << 20;  // capped by net.core.rmem_max; the receiver thread drains it anyway
  ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(ep.port);
  inet_pton(AF_INET, ep.host.c_str(), &addr.sin_addr);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd_);
    throw InputError(url + ": cannot bind " + ep.host + ":" + std::to_string(ep.port) + ": " + why);
  }
  socklen_t len = sizeof addr;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.sin_port);

  g_sigint = false;
  struct sigaction sa{};
  sa.sa_handler = on_sigint;
  sa.sa_flags = SA_RESETHAND;  // a second Ctrl-C terminates as usual
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);

  last_report_ = Clock::now();
  spdlog::info("live: listening on udp://{}:{} for {}-byte {} packets ({}x{}); Ctrl-C ends the run", ep.host, port_,
               batcher_.decoder().format().packet_bytes(), to_string(sensor_->udp_profile), sensor_->columns_per_frame,
               sensor_->pixels_per_column);
  thread_ = std::thread([this] { receive_loop(); });
}

UdpScanSource::~UdpScanSource() {
  stop_requested_ = true;
  if (thread_.joinable()) thread_.join();
  if (fd_ >= 0) ::close(fd_);
  signal(SIGINT, SIG_DFL);
}

std::string UdpScanSource::describe() const {
  return "live " + url_ + " (port " + std::to_string(port_) + ", " + to_string(sensor_->udp_profile) + ", " +
         std::to_string(sensor_->columns_per_frame) + "x" + std::to_string(sensor_->pixels_per_column) + ")";
}

LiveStats UdpScanSource::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

void UdpScanSource::enqueue(ouster::RawFrame&& frame) {
  const auto& fmt = batcher_.decoder().format();
  int missing_columns = 0;
  for (int m = 0; m < frame.width; ++m)
    if (sensor_->in_column_window(m) && !frame.received[m]) ++missing_columns;
  std::lock_guard<std::mutex> lock(mutex_);
  stats_.missing_packets += static_cast<uint64_t>((missing_columns + fmt.columns_per_packet - 1) / fmt.columns_per_packet);
  ++stats_.frames_completed;
  if (queue_.size() >= max_queued_) {
    queue_.pop_front();  // the pipeline is behind: newest data matters most for a live robot
    ++stats_.frames_skipped_behind;
  }
  queue_.push_back({std::move(frame), Clock::now()});
  cv_.notify_one();
}

void UdpScanSource::receive_loop() {
  std::vector<uint8_t> buf(65536);
  std::vector<ouster::RawFrame> done;
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(uint32_t))];
  auto last_packet = Clock::now();
  while (!stop_requested_ && !g_sigint) {
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, 50);
    if (ready <= 0) {
      if (idle_timeout_s_ > 0 && std::chrono::duration<double>(Clock::now() - last_packet).count() > idle_timeout_s_) {
        spdlog::info("live: no packet for {:.1f} s; ending the stream", idle_timeout_s_);
        break;
      }
      continue;
    }
    iovec iov{buf.data(), buf.size()};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) continue;
    last_packet = Clock::now();
    uint64_t kernel_drops = 0;
    bool have_drops = false;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c))
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
        uint32_t v;
        std::memcpy(&v, CMSG_DATA(c), sizeof v);
        kernel_drops = v;
        have_drops = true;
      }
    const bool accepted = batcher_.add_packet(std::span<const uint8_t>(buf.data(), static_cast<std::size_t>(n)), done);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++stats_.datagrams;
      if (!accepted && static_cast<std::size_t>(n) != batcher_.decoder().format().packet_bytes()) ++stats_.wrong_size;
      if (have_drops) stats_.kernel_drops = kernel_drops;
    }
    for (auto& f : done) enqueue(std::move(f));
    done.clear();
  }
  // End of stream by idle timeout: the frame in progress counts, as at the end of a pcap. After
  // Ctrl-C the run ends now; queued frames are not processed.
  if (!g_sigint && !stop_requested_)
    if (auto last = batcher_.flush()) enqueue(std::move(*last));
  std::lock_guard<std::mutex> lock(mutex_);
  receiver_done_ = true;
  cv_.notify_all();
}

void UdpScanSource::report(bool final_report) {
  const LiveStats s = stats();
  const uint64_t expected = s.datagrams + s.missing_packets + s.kernel_drops;
  const double loss_pct = expected ? 100.0 * static_cast<double>(s.missing_packets + s.kernel_drops) / expected : 0.0;
  const bool behind = s.frames_skipped_behind > 0;
  const double mean = s.frames_delivered ? s.latency_ms_sum / s.frames_delivered : 0.0;
  spdlog::info("live{}: {} datagrams, {} scans completed, {} processed; dropped packets: {} lost + {} kernel ({:.2f}%); "
               "{}{} frames skipped; queue latency mean {:.1f} ms, max {:.1f} ms",
               final_report ? " (end)" : "", s.datagrams, s.frames_completed, s.frames_delivered, s.missing_packets,
               s.kernel_drops, loss_pct, behind ? "NOT keeping up: " : "keeping up: ", s.frames_skipped_behind, mean,
               s.latency_ms_max);
  if (s.wrong_size) spdlog::warn("live: {} datagrams were not {}-byte lidar packets", s.wrong_size, batcher_.decoder().format().packet_bytes());
}

std::optional<LidarScan> UdpScanSource::next() {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [&] { return !queue_.empty() || receiver_done_ || g_sigint || stop_requested_; });
  if (g_sigint || stop_requested_ || queue_.empty()) {
    lock.unlock();
    if (g_sigint) spdlog::info("live: interrupted (Ctrl-C); finishing the outputs");
    stop_requested_ = true;
    if (thread_.joinable()) thread_.join();
    report(true);
    return std::nullopt;
  }
  Pending p = std::move(queue_.front());
  queue_.pop_front();
  const double latency = ms_between(p.completed, Clock::now());
  stats_.latency_ms_sum += latency;
  stats_.latency_ms_max = std::max(stats_.latency_ms_max, latency);
  ++stats_.frames_delivered;
  lock.unlock();
  if (std::chrono::duration<double>(Clock::now() - last_report_).count() > 5.0) {
    last_report_ = Clock::now();
    report(false);
  }
  return ouster::make_lidar_scan(p.frame, sensor_, lut_, scans_++);
}

std::unique_ptr<ScanSource> open_udp_source(const std::string& url, const SourceOptions& options) {
  if (options.metadata_path.empty())
    throw ConfigError(url + ": a live sensor needs its metadata JSON: add -m sensor.json (from the sensor's "
                            "/api/v1/sensor/metadata)");
  auto sensor = std::make_shared<const SensorInfo>(ouster::parse_metadata_file(options.metadata_path));
  return std::make_unique<UdpScanSource>(url, std::move(sensor), options);
}

}  // namespace lvo::sources
