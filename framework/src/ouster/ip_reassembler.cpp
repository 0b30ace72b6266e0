#include "lvo/ouster/ip_reassembler.hpp"

#include <algorithm>

namespace lvo::ouster {

IpReassembler::IpReassembler(int64_t timeout_ns, std::size_t max_pending)
    : timeout_ns_(timeout_ns), max_pending_(max_pending) {}

void IpReassembler::expire(int64_t now_ns) {
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (now_ns - it->second.first_seen_ns > timeout_ns_ || now_ns < it->second.first_seen_ns - timeout_ns_) {
      it = pending_.erase(it);
      ++expired_;
    } else {
      ++it;
    }
  }
}

bool IpReassembler::complete(const Pending& p) {
  if (!p.total_bytes) return false;
  uint32_t covered = 0;  // ranges are sorted by start; walk them while they touch
  for (const auto& [start, end] : p.ranges) {
    if (start > covered) return false;
    covered = std::max(covered, end);
  }
  return covered >= *p.total_bytes;
}

std::optional<std::vector<uint8_t>> IpReassembler::add(const Ipv4Fragment& f) {
  expire(f.timestamp_ns);
  const uint64_t end64 = uint64_t{f.offset_bytes} + f.data.size();
  if (end64 > 65535) return std::nullopt;  // not a legal IPv4 datagram
  const auto end = static_cast<uint32_t>(end64);

  const Key key{f.src_ip, f.dst_ip, f.identification, f.protocol};
  auto it = pending_.find(key);
  if (it == pending_.end()) {
    if (pending_.size() >= max_pending_) {  // bounded memory on hostile input: drop the oldest
      auto oldest = std::min_element(pending_.begin(), pending_.end(), [](const auto& a, const auto& b) {
        return a.second.first_seen_ns < b.second.first_seen_ns;
      });
      pending_.erase(oldest);
      ++expired_;
    }
    it = pending_.emplace(key, Pending{}).first;
    it->second.first_seen_ns = f.timestamp_ns;
  }
  Pending& p = it->second;
  if (!f.more_fragments) {
    if (p.total_bytes && *p.total_bytes != end) {  // two different "last" fragments: corrupt
      pending_.erase(it);
      ++expired_;
      return std::nullopt;
    }
    p.total_bytes = end;
  }
  if (p.bytes.size() < end) p.bytes.resize(end);
  std::copy(f.data.begin(), f.data.end(), p.bytes.begin() + f.offset_bytes);
  auto& r = p.ranges[f.offset_bytes];
  r = std::max(r, end);
  if (!complete(p)) return std::nullopt;
  std::vector<uint8_t> out = std::move(p.bytes);
  out.resize(*p.total_bytes);
  pending_.erase(it);
  return out;
}

}  // namespace lvo::ouster
