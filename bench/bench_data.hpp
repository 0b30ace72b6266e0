#pragma once
// Inputs the micro-benchmarks share, loaded once: the lidar packets and the decoded scan of the
// OS-2-128 sample, and the frames/matches derived from it.
#include <memory>
#include <string>
#include <vector>

#include "lvo/lidar_scan.hpp"

namespace lvo::microbench {

struct SampleData {
  std::shared_ptr<const SensorInfo> sensor;
  std::vector<std::vector<uint8_t>> packets;  ///< lidar-port UDP payloads of the recording
  LidarScan scan;                             ///< its first complete scan
  LidarScan scan_yawed;                       ///< the same rotated by kYawPx columns (exact motion)
};

constexpr int kYawPx = 8;

/// nullptr (with `why` set) when the sample recording is not there.
const SampleData* sample_data(std::string* why);

}  // namespace lvo::microbench

/// Skips the benchmark with a message when the sample data is absent.
#define LVO_BENCH_REQUIRE_DATA(state, var)                  \
  std::string lvo_why_;                                     \
  const auto* var = ::lvo::microbench::sample_data(&lvo_why_); \
  if (!var) {                                               \
    (state).SkipWithError(lvo_why_.c_str());                \
    return;                                                 \
  }
