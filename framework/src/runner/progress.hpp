#pragma once
// One self-overwriting progress line on stderr, only when stderr is a terminal.
#include <chrono>
#include <cstdint>

namespace lvo {

class Progress {
 public:
  explicit Progress(bool enabled);
  void update(uint64_t scans, uint64_t fallbacks);
  void finish();

 private:
  bool enabled_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  bool drawn_ = false;
};

}  // namespace lvo
