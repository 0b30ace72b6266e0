#include "runner/progress.hpp"

#include <cstdio>

#include <unistd.h>

namespace lvo {

Progress::Progress(bool enabled)
    : enabled_(enabled && ::isatty(STDERR_FILENO)), start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

void Progress::update(uint64_t scans, uint64_t fallbacks) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && now - last_draw_ < std::chrono::milliseconds(100)) return;  // ~10 redraws/s
  last_draw_ = now;
  drawn_ = true;
  const double s = std::chrono::duration<double>(now - start_).count();
  std::fprintf(stderr, "\r  %llu scans  %.1f scans/s  %llu fallbacks ", static_cast<unsigned long long>(scans),
               s > 0 ? scans / s : 0.0, static_cast<unsigned long long>(fallbacks));
  std::fflush(stderr);
}

void Progress::finish() {
  if (enabled_ && drawn_) std::fprintf(stderr, "\n");
}

}  // namespace lvo
